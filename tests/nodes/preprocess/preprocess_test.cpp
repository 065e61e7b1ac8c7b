// The preprocessing nodes against their formulas and OpenCV called directly.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/preprocess/gamma_lut.hpp"

namespace {

cv::Mat scene() {
  cv::Mat img(120, 160, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, {0, 0}, 2);
  cv::rectangle(img, {40, 30}, {120, 90}, cv::Scalar(240, 200, 30), cv::FILLED);
  return img;
}

cv::Mat run(const std::string& yaml, const cv::Mat& in) {
  hf::NodeRunner r(yaml);
  r.set("image", in);
  r.step();
  return r.output("image").get<cv::Mat>();
}

TEST(GammaLut, MatchesThePowerLaw) {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<uchar>(i) = static_cast<uchar>(i);
  const cv::Mat out = run("type: gamma_lut\nparams: { gamma: 1.25 }", ramp);
  for (int i = 0; i < 256; ++i)
    EXPECT_EQ(out.at<uchar>(i), cv::saturate_cast<uchar>(255 * std::pow(i / 255.0, 1 / 1.25)));
  EXPECT_GT(out.at<uchar>(128), 128);  // mid-tones lifted
  EXPECT_EQ(run("type: gamma_lut\nparams: { gamma: 1.0 }", ramp).at<uchar>(77), 77);
}

TEST(GammaLut, TargetMeanLiftsADarkFrameToTheTargetAndIsLimited) {
  // Mean 51/255 = 0.2 -> gamma ln 0.2 / ln 0.5 = 2.32, which maps 51 to 0.5 x 255.
  cv::Mat dark(40, 60, CV_8UC3, cv::Scalar(51, 51, 51));
  EXPECT_NEAR(hf::nodes::auto_gamma(dark, 0.5, 3.0), std::log(0.2) / std::log(0.5), 1e-9);
  const cv::Mat out = run("type: gamma_lut\nparams: { target_mean: 0.5 }", dark);
  EXPECT_NEAR(out.at<cv::Vec3b>(10, 10)[0], 127.5, 1.0);
  // Limited to max_gamma: mean 0.02 would want gamma 5.6.
  cv::Mat black(40, 60, CV_8UC1, cv::Scalar(5));
  EXPECT_DOUBLE_EQ(hf::nodes::auto_gamma(black, 0.5, 3.0), 3.0);
  EXPECT_EQ(run("type: gamma_lut\nparams: { target_mean: 0.5, max_gamma: 3 }", black).at<uchar>(0),
            cv::saturate_cast<uchar>(255 * std::pow(5 / 255.0, 1 / 3.0)));
  // A bright frame is darkened towards the target; a frame at the target is left alone.
  cv::Mat mid(10, 10, CV_8UC1, cv::Scalar(128));
  EXPECT_NEAR(hf::nodes::auto_gamma(mid, 128 / 255.0, 3.0), 1.0, 1e-9);
  cv::Mat bright(10, 10, CV_8UC1, cv::Scalar(230));
  EXPECT_LT(hf::nodes::auto_gamma(bright, 0.5, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(hf::nodes::auto_gamma(cv::Mat(), 0.5, 3.0), 1.0);
}

TEST(VignetteCorrect, GainIsOneAtTheCentreAndOnePlusKAtTheCorners) {
  cv::Mat flat(101, 201, CV_8UC1, cv::Scalar(100));
  const cv::Mat out = run("type: vignette_correct\nparams: { k: 0.65 }", flat);
  EXPECT_EQ(out.at<uchar>(50, 100), 100);
  EXPECT_EQ(out.at<uchar>(0, 0), 165);
  EXPECT_EQ(out.at<uchar>(100, 200), 165);
  // Halfway along the x axis: d^2 = 50^2 / (100^2 + 50^2) = 0.2.
  EXPECT_EQ(out.at<uchar>(50, 150), 113);
}

TEST(Denoise, EachMethodIsItsOpenCvFilter) {
  const cv::Mat img = scene();
  cv::Mat want;
  cv::fastNlMeansDenoisingColored(img, want, 8, 8, 7, 21);
  EXPECT_EQ(cv::norm(run("type: denoise\nparams: { method: nlm }", img), want, cv::NORM_INF), 0);
  cv::bilateralFilter(img, want, 5, 30, 5);
  EXPECT_EQ(cv::norm(run("type: denoise\nparams: { method: bilateral }", img), want, cv::NORM_INF),
            0);
  cv::medianBlur(img, want, 3);
  EXPECT_EQ(cv::norm(run("type: denoise\nparams: { method: median }", img), want, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(run("type: denoise\nparams: { method: none }", img), img, cv::NORM_INF), 0);
}

TEST(UnsharpMask, IsAmountTimesImageMinusBlur) {
  const cv::Mat img = scene();
  cv::Mat blur, want;
  cv::GaussianBlur(img, blur, {0, 0}, 1.2);
  cv::addWeighted(img, 1.6, blur, -0.6, 0, want);
  const cv::Mat got = run("type: unsharp_mask\nparams: { amount: 1.6, sigma: 1.2 }", img);
  EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(got, img, cv::NORM_INF), 10);
}

TEST(ToGrey, IsTheBt601Weighting) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(10, 200, 50));  // B, G, R
  const cv::Mat g = run("type: to_grey", px);
  ASSERT_EQ(g.type(), CV_8UC1);
  EXPECT_NEAR(g.at<uchar>(0, 0), 0.299 * 50 + 0.587 * 200 + 0.114 * 10, 1.0);
}

}  // namespace
