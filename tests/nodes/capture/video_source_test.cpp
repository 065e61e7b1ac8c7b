// video_source on real files (OpenCV's sample video and chessboard images), and its errors.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "tests/common/test_data.hpp"

namespace {

TEST(VideoSource, ReadsEveryFrameOfARealVideo) {
  HF_REQUIRE_DATA(video, "opencv-samples/tree.avi");
  cv::VideoCapture ref(video.string());
  hf::NodeRunner r("type: video_source\nparams: { uri: '" + video.string() + "' }");
  int n = 0;
  cv::Mat expect;
  while (r.step()) {
    ASSERT_TRUE(ref.read(expect));
    const cv::Mat& got = r.output("image").get<cv::Mat>();
    EXPECT_EQ(cv::norm(got, expect, cv::NORM_INF), 0) << "frame " << n;
    ++n;
  }
  EXPECT_FALSE(ref.read(expect));
  // Not only equal to what OpenCV decodes (both would be 0 frames on a damaged file): the 68
  // frames OpenCV 4.6 (Debian 12's FFmpeg) decodes from the sample. Its header claims 444.
  HF_REQUIRE_COUNT(n, 68, "frames of tree.avi");
}

TEST(VideoSource, ReadsAnImageSequenceGlobInOrder) {
  HF_REQUIRE_DATA(dir, "opencv-samples");
  hf::NodeRunner r("type: video_source\nparams: { uri: '" + (dir / "left0*.jpg").string() +
                   "', fps: 5 }");
  std::vector<cv::String> files;
  cv::glob((dir / "left0*.jpg").string(), files);
  std::sort(files.begin(), files.end());
  HF_REQUIRE_COUNT(files.size(), 9, "left0*.jpg chessboard views");  // left01..09
  for (const auto& f : files) {
    ASSERT_TRUE(r.step());
    EXPECT_EQ(cv::norm(r.output("image").get<cv::Mat>(), cv::imread(f), cv::NORM_INF), 0) << f;
  }
  EXPECT_FALSE(r.step());
  EXPECT_NEAR(r.output("image").timestamp().media_time_s, 0, 1e-9);
}

TEST(VideoSource, MissingInputsAreClearErrors) {
  auto open_error = [](const std::string& uri) {
    hf::NodeRunner r("type: video_source\nparams: { uri: '" + uri + "' }");
    try {
      r.step();
    } catch (const hf::RuntimeError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(open_error("/nonexistent/video.avi").find("no such file: '/nonexistent/video.avi'"),
            std::string::npos);
  EXPECT_NE(open_error("/nonexistent/*.png").find("no files match"), std::string::npos);
  EXPECT_NE(open_error("99").find("cannot open camera 99"), std::string::npos);
  EXPECT_NE(open_error("").find("no 'uri' given"), std::string::npos);
}

TEST(VideoSource, DeviceIndexAndUrlsAreLive) {
  hf::NodeRunner cam("type: video_source\nparams: { uri: '0' }");
  EXPECT_TRUE(cam.node().live());
  hf::NodeRunner file("type: video_source\nparams: { uri: 'x.avi' }");
  EXPECT_FALSE(file.node().live());
}

}  // namespace
