// depth_png_source's media time: numbered files are frame numbers of the recording (the SR305
// folders keep every 20th frame), so nodes counting frames see the frames between them.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/node_runner.hpp"

namespace hf::lack {
namespace {

std::vector<double> media_times(const std::filesystem::path& dir) {
  NodeRunner r("type: depth_png_source\nparams: { dir: \"" + dir.string() +
               "\", depth_unit_mm: 0.125, fps: 30 }");
  std::vector<double> t;
  while (r.step()) t.push_back(r.output("depth").timestamp().media_time_s);
  return t;
}

TEST(DepthPngSourceTime, NumberedFilesAreFrameNumbersOfTheRecording) {
  const auto dir = std::filesystem::temp_directory_path() / "hf_depth_png_time";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const cv::Mat d(4, 4, CV_16UC1, cv::Scalar(4800));
  for (const char* n : {"30.png", "50.png", "110.png"}) cv::imwrite((dir / n).string(), d);
  const auto t = media_times(dir);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0], 0);
  EXPECT_DOUBLE_EQ(t[1], 20 / 30.0);
  EXPECT_DOUBLE_EQ(t[2], 80 / 30.0);
  // A name that is no number: every frame is the next one.
  cv::imwrite((dir / "still.png").string(), d);
  const auto u = media_times(dir);
  ASSERT_EQ(u.size(), 4u);
  for (size_t i = 0; i < u.size(); ++i) EXPECT_DOUBLE_EQ(u[i], i / 30.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hf::lack
