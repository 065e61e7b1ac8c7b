// The frame-quality gates against their definitions, and the mono calibration of the 50 real
// ESP32 views through source -> gates -> corners -> reject_views -> calibrate_camera.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/calib/calib_types.hpp"
#include "nodes/calib/calibrate_camera.hpp"
#include "nodes/quality/blur_gate.hpp"
#include "nodes/quality/noise_gate.hpp"
#include "nodes/quality/quality_types.hpp"
#include "tests/common/test_data.hpp"

namespace {

cv::Mat checker(int cell = 20) {
  cv::Mat img(240, 320, CV_8UC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<uchar>(y, x) = ((x / cell + y / cell) % 2) ? 220 : 30;
  return img;
}

TEST(BlurGate, ScoreIsTheLaplacianVarianceAndBlurIsRejected) {
  const cv::Mat sharp = checker();
  cv::Mat lap;
  cv::Laplacian(sharp, lap, CV_64F);
  cv::Scalar m, s;
  cv::meanStdDev(lap, m, s);
  hf::NodeRunner r("type: blur_gate\nparams: { min_variance: 120 }");
  r.set("image", sharp);
  r.step();
  EXPECT_NEAR(r.get<hf::FrameQuality>("quality")->score, s[0] * s[0], 1e-6);
  EXPECT_TRUE(r.get<hf::FrameQuality>("quality")->accepted);
  EXPECT_NE(r.get<cv::Mat>("image"), nullptr);
  cv::Mat blurred;
  cv::GaussianBlur(sharp, blurred, {0, 0}, 6);
  r.set("image", blurred);
  r.step();
  const auto* q = r.get<hf::FrameQuality>("quality");
  EXPECT_FALSE(q->accepted);
  EXPECT_LT(q->score, 120);
  EXPECT_NE(q->reason.find("blurred"), std::string::npos);
  EXPECT_EQ(r.get<cv::Mat>("image"), nullptr);
}

TEST(NoiseGate, ResidualAgainstTheRunningMean) {
  const cv::Mat clean = checker();
  cv::Mat smooth, diff;
  cv::GaussianBlur(clean, smooth, {5, 5}, 0);
  cv::absdiff(clean, smooth, diff);
  EXPECT_NEAR(hf::nodes::high_frequency_residual(clean, 5), cv::mean(diff)[0], 1e-9);
  hf::NodeRunner r("type: noise_gate\nparams: { factor: 1.10 }");
  for (int i = 0; i < 4; ++i) {
    r.set("image", clean);
    r.step();
    EXPECT_TRUE(r.get<hf::FrameQuality>("quality")->accepted);
  }
  cv::Mat noise(clean.size(), CV_16SC1), noisy;
  cv::randn(noise, 0, 25);
  clean.convertTo(noisy, CV_16SC1);
  noisy += noise;
  noisy.convertTo(noisy, CV_8UC1);
  r.set("image", noisy);
  r.step();
  const auto* q = r.get<hf::FrameQuality>("quality");
  EXPECT_FALSE(q->accepted);
  EXPECT_NE(q->reason.find("noisy"), std::string::npos);
}

TEST(RejectViews, AGateRejectionBecomesTheViewsReason) {
  hf::ChessboardCorners c;
  c.name = "v.jpg";
  c.found_left = true;
  hf::FrameQuality blur{"blur", 50, 120, false, "blurred: Laplacian variance 50 < 120"};
  hf::NodeRunner r("type: reject_views");
  r.set("corners", c);
  r.set("blur", blur);
  r.step();
  EXPECT_EQ(r.get<hf::ChessboardCorners>("corners")->reason, blur.reason);
  r.set("corners", c);
  r.step();
  EXPECT_TRUE(r.get<hf::ChessboardCorners>("corners")->usable());
}

TEST(CalibrateMono, RealEsp32ViewsUseAtLeast45WithRmsAtMost03) {
  HF_REQUIRE_DATA(dir, "esp32-cam/calibration");
  const std::string glob = (dir / "*.jpg").string();
  hf::NodeRunner src("type: chessboard_source\nparams: { left_glob: '" + glob + "', mono: true }");
  hf::NodeRunner blur("type: blur_gate\nparams: { min_variance: 120 }");
  hf::NodeRunner noise("type: noise_gate\nparams: { factor: 1.10, reference_glob: '" + glob +
                       "' }");
  hf::NodeRunner corners(
      "type: chessboard_corners\nparams: { cols: 9, rows: 6, subpix_window: 11 }");
  hf::NodeRunner reject("type: reject_views");
  hf::NodeRunner calib("type: calibrate_camera\nparams: { path: mono.yml, cols: 9, rows: 6 }");
  int views = 0;
  while (src.step()) {
    ++views;
    blur.set("image", src.output("left"));
    blur.step();
    noise.set("image", src.output("left"));
    noise.step();
    corners.set("left", src.output("left"));
    corners.set("name", src.output("name"));
    corners.step();
    reject.set("corners", corners.output("corners"));
    reject.set("blur", blur.output("quality"));
    reject.set("noise", noise.output("quality"));
    reject.step();
    calib.set("corners", reject.output("corners"));
    calib.step();
  }
  calib.close();
  std::vector<cv::String> files;
  cv::glob(glob, files);
  EXPECT_EQ(views, static_cast<int>(files.size()));
  HF_REQUIRE_COUNT(views, 50, "ESP32 calibration views");  // the data README: calib_00..49
  const auto& res = dynamic_cast<hf::nodes::CalibrateCamera&>(calib.node()).result();
  EXPECT_GE(res.used, 45);
  EXPECT_LE(res.rms, 0.3);
  EXPECT_EQ(res.used + static_cast<int>(res.rejected.size()), views);
  EXPECT_TRUE(std::filesystem::exists(calib.out_dir() / "mono.yml"));
  // These views are nearly fronto-parallel (0.2-1.4 degrees), so they do not determine the focal
  // length: the node says so, with a sigma above 2% of fx. OpenCV 4.6's own sigma (its
  // pseudo-inverse drops the undetermined direction) claims a tenth of a pixel.
  const auto& cam = res.left;
  EXPECT_GT(cam.camera_matrix_std[0], 0.02 * cam.camera_matrix(0, 0));
  EXPECT_LT(cam.opencv_camera_matrix_std[0], 1.0);
  ASSERT_EQ(res.warnings.size(), 2u) << ::testing::PrintToString(res.warnings);
  EXPECT_EQ(res.warnings[0].rfind("focal length poorly constrained: fx = ", 0), 0u);
  EXPECT_EQ(res.warnings[1].rfind("all views nearly fronto-parallel", 0), 0u);
}

}  // namespace
