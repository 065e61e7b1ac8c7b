#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf {
namespace {

// Eq. (1) evaluated by hand, pixel by pixel, from OpenCV's YCrCb conversion.
TEST(SkinMask, EqualsEquationOneWithoutCleanUp) {
  cv::Mat img(64, 64, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  NodeRunner r("type: skin_mask\nparams: { open_px: 0, close_px: 0 }");
  r.set("image", img);
  r.step();
  const cv::Mat& mask = r.output("mask").get<cv::Mat>();
  ASSERT_EQ(mask.type(), CV_8UC1);
  cv::Mat ycrcb;
  cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
  int skin = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = ycrcb.at<cv::Vec3b>(y, x);
      const bool want = p[2] >= 77 && p[2] <= 127 && p[1] >= 133 && p[1] <= 173;
      skin += want;
      ASSERT_EQ(mask.at<uchar>(y, x), want ? 255 : 0) << x << "," << y;
    }
  EXPECT_GT(skin, 0);  // the random image does contain skin-coloured pixels
}

TEST(SkinMask, ParametersMoveTheThresholdAndCleanUpRemovesSpecks) {
  cv::Mat img(100, 100, CV_8UC3, cv::Scalar(200, 120, 60));  // blue-ish background: not skin
  cv::rectangle(img, {30, 30, 40, 40}, cv::Scalar(120, 150, 210), cv::FILLED);  // a skin tone
  img.at<cv::Vec3b>(5, 5) = cv::Vec3b(120, 150, 210);                           // a one-pixel speck
  NodeRunner r("type: skin_mask\nparams: { open_px: 3, close_px: 3 }");
  r.set("image", img);
  r.step();
  const cv::Mat& m = r.output("mask").get<cv::Mat>();
  EXPECT_EQ(m.at<uchar>(50, 50), 255);
  EXPECT_EQ(m.at<uchar>(5, 5), 0);
  EXPECT_EQ(m.at<uchar>(10, 90), 0);

  cv::Mat ycrcb;
  cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
  const int cr = ycrcb.at<cv::Vec3b>(50, 50)[1];
  NodeRunner tight("type: skin_mask\nparams: { cr_min: " + std::to_string(cr + 1) + " }");
  tight.set("image", img);
  tight.step();
  EXPECT_EQ(tight.output("mask").get<cv::Mat>().at<uchar>(50, 50), 0);
}

TEST(SkinMask, WrongTypeEmptyInputAndBadRange) {
  NodeRunner r("type: skin_mask");
  EXPECT_THROW(r.step(), RuntimeError);
  r.set("image", cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
  EXPECT_THROW(r.step(), RuntimeError);
  EXPECT_ANY_THROW(NodeRunner("type: skin_mask\nparams: { cb_min: 130, cb_max: 120 }"));
}

// A hand-like silhouette: a palm disk with four long spread fingers (three deep gaps and two
// at the sides), and a big disk without gaps.
cv::Mat hand_and_disk(bool with_disk) {
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  const cv::Point palm(200, 300);
  cv::circle(m, palm, 50, 255, cv::FILLED);
  for (int i = 0; i < 4; ++i) {
    const double a = (-125 + 23 * i) * CV_PI / 180;
    const cv::Point tip =
        palm + cv::Point(static_cast<int>(105 * std::cos(a)), static_cast<int>(105 * std::sin(a)));
    cv::line(m, palm, tip, 255, 20);
  }
  if (with_disk) cv::circle(m, {480, 250}, 140, 255, cv::FILLED);
  return m;
}

TEST(HandContour, SizeGatesLargestPerimeterAndFingerDefects) {
  NodeRunner small("type: hand_contour");
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::circle(m, {100, 100}, 12, 255, cv::FILLED);  // perimeter ~75 < 100: no hand
  small.set("mask", m);
  small.step();
  EXPECT_TRUE(small.output("contour").empty());

  NodeRunner largest("type: hand_contour\nparams: { select: largest_perimeter }");
  largest.set("mask", hand_and_disk(true));
  largest.step();
  const auto* c = largest.get<HandContour>("contour");
  ASSERT_NE(c, nullptr);
  EXPECT_GT(cv::boundingRect(c->points).x, 320);  // the disk (perimeter ~880) wins
  EXPECT_NEAR(c->perimeter, cv::arcLength(c->points, true), 1e-9);
  EXPECT_NEAR(cv::boundingRect(c->points).width, 281, 2);

  NodeRunner fingers("type: hand_contour\nparams: { select: finger_defects }");
  fingers.set("mask", hand_and_disk(true));
  fingers.step();
  const auto* h = fingers.get<HandContour>("contour");
  ASSERT_NE(h, nullptr);
  EXPECT_LT(cv::boundingRect(h->points).x, 200);  // the hand, though its perimeter is smaller
  EXPECT_LT(h->perimeter, c->perimeter);
  EXPECT_GE(h->finger_defects, 3);
  EXPECT_NEAR(h->area, cv::contourArea(h->points), 1e-9);

  NodeRunner only_disk("type: hand_contour\nparams: { select: finger_defects }");
  cv::Mat disk = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::circle(disk, {320, 240}, 100, 255, cv::FILLED);
  only_disk.set("mask", disk);
  only_disk.step();
  EXPECT_TRUE(only_disk.output("contour").empty());
}

TEST(HandContour, WrongTypeIsAnError) {
  NodeRunner r("type: hand_contour");
  r.set("mask", cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_THROW(r.step(), RuntimeError);
}

}  // namespace
}  // namespace hf
