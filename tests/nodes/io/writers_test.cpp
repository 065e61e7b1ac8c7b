// video_writer, image_writer, jsonl_writer: files appear only when complete, and read back.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"

namespace {

cv::Mat frame(int k) {
  return cv::Mat(48, 64, CV_8UC3, cv::Scalar(k * 20, 100, 200 - k * 10));
}

TEST(VideoWriter, WritesEveryFrameAndAppearsOnlyAtClose) {
  hf::NodeRunner r("type: video_writer\nparams: { path: clip.avi, fps: 10 }");
  for (int k = 0; k < 8; ++k) {
    r.set("image", frame(k));
    r.step();
  }
  r.step();  // an empty packet is skipped
  const auto path = r.out_dir() / "clip.avi";
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::exists(r.out_dir() / "clip.partial.avi"));
  r.close();
  ASSERT_TRUE(std::filesystem::exists(path));
  cv::VideoCapture cap(path.string());
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) {
    EXPECT_LT(cv::norm(f, frame(n), cv::NORM_L1) / f.total(), 6.0)
        << "frame " << n;  // MJPG is lossy
    ++n;
  }
  EXPECT_EQ(n, 8);
}

TEST(VideoWriter, RejectsWrongTypesAndSizeChanges) {
  hf::NodeRunner r("type: video_writer");
  r.set("image", cv::Mat(10, 10, CV_16UC1));
  EXPECT_THROW(r.step(), hf::RuntimeError);
  hf::NodeRunner s("type: video_writer");
  s.set("image", frame(0));
  s.step();
  s.set("image", cv::Mat(10, 10, CV_8UC3));
  EXPECT_THROW(s.step(), hf::RuntimeError);
}

TEST(ImageWriter, NamesFilesByFrameAndKeepsSixteenBitDepth) {
  hf::NodeRunner r("type: image_writer\nparams: { path: 'd/%03d.png', every: 2 }");
  cv::Mat depth(4, 4, CV_16UC1, cv::Scalar(1234));
  for (int k = 0; k < 4; ++k) {
    r.set("image", depth);
    r.step();
  }
  EXPECT_TRUE(std::filesystem::exists(r.out_dir() / "d/000.png"));
  EXPECT_FALSE(std::filesystem::exists(r.out_dir() / "d/001.png"));
  const cv::Mat back = cv::imread((r.out_dir() / "d/002.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(back.at<uint16_t>(0, 0), 1234);
}

TEST(ImageWriter, PatternMustHaveOneConversion) {
  // A graph error, found when the parameters are checked (before open).
  EXPECT_THROW(hf::NodeRunner("type: image_writer\nparams: { path: 'frame.png' }"),
               hf::ConfigError);
  EXPECT_THROW(hf::NodeRunner("type: image_writer\nparams: { path: '%s.png' }"), hf::ConfigError);
}

TEST(JsonlWriter, OneObjectPerFrameWithNullForEmpty) {
  hf::NodeRunner r("type: jsonl_writer\nparams: { path: log.jsonl }");
  r.set("in", int64_t{5});
  r.step();
  r.step();
  r.set("in", std::string("x"));
  r.step();
  r.close();
  std::ifstream in(r.out_dir() / "log.jsonl");
  std::vector<nlohmann::json> lines;
  std::string l;
  while (std::getline(in, l)) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["value"], 5);
  EXPECT_TRUE(lines[1]["value"].is_null());
  EXPECT_EQ(lines[2]["value"], "x");
  EXPECT_EQ(lines[2]["frame"], 2);
}

struct NoJson {};

}  // namespace

HF_DECLARE_TYPE(NoJson, "NoJson")

namespace {

TEST(JsonlWriter, TypeWithoutJsonIsAnError) {
  hf::NodeRunner r("type: jsonl_writer");
  r.set("in", NoJson{});
  EXPECT_THROW(r.step(), hf::RuntimeError);
}

TEST(Display, WithoutADisplayItFailsAtOpen) {
  const char* d = std::getenv("DISPLAY");
  const std::string saved = d ? d : "";
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  hf::NodeRunner r("type: display");
  r.set("image", frame(0));
  EXPECT_THROW(r.step(), hf::ConfigError);
  if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
}

}  // namespace
