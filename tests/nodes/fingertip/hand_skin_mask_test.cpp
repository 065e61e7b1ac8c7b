// hand_skin_mask on constructed images (known skin, soil and glare areas) against the direct
// OpenCV computation, and pointing_fingertip's cap_centre on a drawn finger of known width.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/fingertip/hand_skin_mask.hpp"
#include "nodes/fingertip/pointing_fingertip.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/types/hand_types.hpp"

namespace {

// BGR of a YCrCb colour (OpenCV's conversion, so the test uses the node's colour space).
cv::Scalar bgr_of(int y, int cr, int cb) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(y, cr, cb)), out;
  cv::cvtColor(px, out, cv::COLOR_YCrCb2BGR);
  const auto v = out.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}

// Green background; a bright skin hand (Y 170) from the bottom with a clipped-white fingertip;
// dark soil of the same chroma (Y 90) on the left; a clipped white patch (sky) not touching it.
struct Scene {
  cv::Mat image;
  cv::Rect hand{280, 200, 80, 280}, glare{300, 150, 40, 50}, soil{20, 250, 200, 200},
      sky{500, 20, 100, 60};
};

Scene scene() {
  Scene s;
  s.image = cv::Mat(480, 640, CV_8UC3, bgr_of(120, 110, 110));
  cv::rectangle(s.image, s.hand, bgr_of(170, 150, 112), cv::FILLED);
  cv::rectangle(s.image, s.glare, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(s.image, s.soil, bgr_of(90, 150, 112), cv::FILLED);
  cv::rectangle(s.image, s.sky, cv::Scalar(255, 255, 255), cv::FILLED);
  return s;
}

double fraction_set(const cv::Mat& mask, const cv::Rect& r) {
  return static_cast<double>(cv::countNonZero(mask(r))) / r.area();
}

}  // namespace

TEST(HandSkinMask, KeepsTheBrightHandAndItsGlareDropsDarkSoilAndLoneWhite) {
  const Scene s = scene();
  hf::NodeRunner r("type: hand_skin_mask");
  r.set("image", s.image);
  r.step();
  const cv::Mat& m = r.output("mask").get<cv::Mat>();
  ASSERT_EQ(m.type(), CV_8UC1);
  ASSERT_EQ(m.size(), s.image.size());
  const cv::Rect inner_hand(s.hand.x + 5, s.hand.y + 5, s.hand.width - 10, s.hand.height - 10);
  EXPECT_EQ(fraction_set(m, inner_hand), 1.0);
  EXPECT_GT(fraction_set(m, s.glare), 0.95);  // clipped, touching the hand: skin
  EXPECT_EQ(fraction_set(m, s.soil), 0.0);    // same chroma, darker Otsu class
  EXPECT_EQ(fraction_set(m, s.sky), 0.0);     // clipped, touching no skin
  EXPECT_EQ(m.at<uchar>(100, 100), 0);        // green background
}

TEST(HandSkinMask, WithoutTheSplitAndHighlightsItIsEquationOneWithTheCleanUp) {
  const Scene s = scene();
  hf::nodes::HandSkinMaskParams p;
  p.luma_split = "none";
  p.max_highlight_frac = 0;
  const cv::Mat got = hf::nodes::hand_skin_mask(s.image, p);
  cv::Mat ycrcb, want;
  cv::cvtColor(s.image, ycrcb, cv::COLOR_BGR2YCrCb);
  cv::inRange(ycrcb, cv::Scalar(0, 133, 77), cv::Scalar(255, 173, 127), want);
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
  cv::morphologyEx(want, want, cv::MORPH_OPEN, k);
  cv::morphologyEx(want, want, cv::MORPH_CLOSE, k);
  EXPECT_EQ(cv::countNonZero(got != want), 0);
  EXPECT_GT(fraction_set(got, s.soil), 0.95);  // eq. (1) alone keeps the soil
}

TEST(HandSkinMask, LargeClippedAreasAreNotSkinAndBadInputIsAnError) {
  Scene s = scene();
  // The glare grown to 4 % of the image, above max_highlight_frac 0.02.
  const cv::Rect big(280, 60, 160, 140);
  cv::rectangle(s.image, big, cv::Scalar(255, 255, 255), cv::FILLED);
  hf::NodeRunner r("type: hand_skin_mask");
  r.set("image", s.image);
  r.step();
  EXPECT_EQ(fraction_set(r.output("mask").get<cv::Mat>(), cv::Rect(300, 70, 120, 60)), 0.0);
  hf::NodeRunner bad("type: hand_skin_mask");
  bad.set("image", cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
  EXPECT_THROW(bad.step(), std::exception);
  EXPECT_THROW(hf::NodeRunner("type: hand_skin_mask\nparams: { cr_min: 180, cr_max: 170 }"),
               std::exception);
}

TEST(PointingFingertip, CapCentreIsThePadCentreOfARoundFingertip) {
  // A vertical finger of half-width 12 from the bottom border, its round end centred at (320, 200).
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::rectangle(m, cv::Point(308, 200), cv::Point(332, 479), cv::Scalar(255), cv::FILLED);
  cv::circle(m, {320, 200}, 12, cv::Scalar(255), cv::FILLED);
  std::vector<std::vector<cv::Point>> cs;
  cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(cs.size(), 1u);
  hf::HandContour c;
  c.points = cs[0];
  c.image_size = m.size();
  hf::NodeRunner vertex("type: pointing_fingertip");
  vertex.set("contour", c);
  vertex.step();
  ASSERT_NE(vertex.get<hf::Fingertip>("tip"), nullptr);
  EXPECT_NEAR(vertex.get<hf::Fingertip>("tip")->point.y, 188, 1.5);  // the extreme point
  // pi/2 x 12 ~ 19 px of arc either way reaches the cap's ends, whose midpoint is the centre.
  hf::NodeRunner pad("type: pointing_fingertip\nparams: { cap_arc_px: 19 }");
  pad.set("contour", c);
  pad.step();
  const auto* got = pad.get<hf::Fingertip>("tip");
  ASSERT_NE(got, nullptr);
  EXPECT_LT(cv::norm(got->point - cv::Point2f(320, 200)), 3.0);
  // Direct check of the helper: zero arc is the vertex itself.
  EXPECT_EQ(hf::nodes::cap_centre(c.points, 0, 0), cv::Point2f(c.points[0]));
}

TEST(HandSkinMask, OtsuThresholdMatchesOpenCVOnTheMaskedPixels) {
  cv::Mat grey(97, 131, CV_8UC1), mask(97, 131, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(grey, cv::RNG::NORMAL, 90, 20);
  cv::Mat bright(grey.size(), CV_8UC1);
  rng.fill(bright, cv::RNG::NORMAL, 180, 15);
  bright(cv::Rect(60, 0, 71, 97)).copyTo(grey(cv::Rect(60, 0, 71, 97)));
  rng.fill(mask, cv::RNG::UNIFORM, 0, 2);
  mask *= 255;
  std::vector<uchar> values;
  for (int i = 0; i < static_cast<int>(grey.total()); ++i)
    if (mask.data[i]) values.push_back(grey.data[i]);
  cv::Mat column(values, false), unused;
  const double want = cv::threshold(column, unused, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  EXPECT_EQ(hf::nodes::otsu_threshold(grey, mask), static_cast<int>(want));
  EXPECT_EQ(hf::nodes::otsu_threshold(grey, cv::Mat::zeros(grey.size(), CV_8UC1)), -1);
  EXPECT_EQ(hf::nodes::otsu_threshold(cv::Mat(grey.size(), CV_8UC1, cv::Scalar(50)), mask), -1);
}
