// The fingertip chain of the egocentric system: the region mask, the pointing fingertip on a
// drawn hand with a known tip, and the One-Euro filter against its defining equations.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/types/hand_types.hpp"

namespace {

hf::ScreenQuad region(float x0, float y0, float x1, float y1) {
  hf::ScreenQuad q;
  q.image_size = {800, 600};
  q.corners = {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  return q;
}

// A forearm entering from the bottom-right border, a fist, and an index finger pointing up-left
// whose tip is at `tip`.
cv::Mat drawn_pointing_hand(cv::Point tip) {
  cv::Mat m = cv::Mat::zeros(600, 800, CV_8UC1);
  cv::line(m, {700, 599}, {560, 420}, cv::Scalar(255), 70);    // forearm from the border
  cv::circle(m, {540, 400}, 55, cv::Scalar(255), cv::FILLED);  // fist
  cv::line(m, {520, 360}, tip, cv::Scalar(255), 22);           // index finger
  cv::circle(m, tip, 11, cv::Scalar(255), cv::FILLED);
  return m;
}

hf::HandContour contour_of(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> cs;
  cv::findContours(mask.clone(), cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  hf::HandContour c;
  c.image_size = mask.size();
  for (const auto& k : cs)
    if (k.size() > c.points.size()) c.points = k;
  return c;
}

TEST(RegionMask, KeepsOnlyTheInsideOfTheRegion) {
  cv::Mat mask(600, 800, CV_8UC1, cv::Scalar(255));
  hf::NodeRunner r("type: region_mask\nparams: { inset_px: 2 }");
  r.set("mask", mask);
  r.set("region", region(100, 100, 500, 400));
  r.step();
  const cv::Mat& got = r.output("mask").get<cv::Mat>();
  EXPECT_EQ(got.at<uchar>(250, 300), 255);
  EXPECT_EQ(got.at<uchar>(50, 50), 0);
  EXPECT_EQ(got.at<uchar>(100, 300), 0);  // on the edge: inset
  EXPECT_NEAR(cv::countNonZero(got), 397 * 297, 400 + 300);
  // No region: nothing is inside it.
  r.set("mask", mask);
  r.step();
  EXPECT_EQ(cv::countNonZero(r.output("mask").get<cv::Mat>()), 0);
}

TEST(PointingFingertip, FindsTheTipOfAPointingHandEnteringFromTheBorder) {
  const cv::Point tip(420, 180);
  hf::NodeRunner r("type: pointing_fingertip");
  r.set("contour", contour_of(drawn_pointing_hand(tip)));
  r.step();
  const auto* got = r.get<hf::Fingertip>("tip");
  ASSERT_NE(got, nullptr);
  // The drawn tip is a disc of radius 11 around `tip`; the hull's extreme lies on its rim.
  EXPECT_LT(cv::norm(got->point - cv::Point2f(tip)), 13);
  EXPECT_EQ(got->finger, 1);
}

TEST(PointingFingertip, TipOutsideTheRegionIsNoTip) {
  hf::NodeRunner r("type: pointing_fingertip");
  r.set("contour", contour_of(drawn_pointing_hand({420, 180})));
  r.set("region", region(100, 250, 500, 580));
  r.step();
  EXPECT_EQ(r.get<hf::Fingertip>("tip"), nullptr);
}

TEST(PointingFingertip, FingerCutByTheRegionUsesTheRegionBorderAsBase) {
  // Only the finger lies in the region; it enters through the region's bottom edge.
  const cv::Point tip(300, 150);
  cv::Mat m = cv::Mat::zeros(600, 800, CV_8UC1);
  cv::line(m, {330, 302}, tip, cv::Scalar(255), 20);
  hf::NodeRunner r("type: pointing_fingertip");
  r.set("contour", contour_of(m));
  r.set("region", region(100, 100, 600, 304));
  r.step();
  const auto* got = r.get<hf::Fingertip>("tip");
  ASSERT_NE(got, nullptr);
  EXPECT_LT(cv::norm(got->point - cv::Point2f(tip)), 12);
}

TEST(OneEuroFilter, FollowsItsEquationsAndRestartsAfterAGap) {
  hf::NodeRunner r("type: one_euro_filter\nparams: { min_cutoff: 1.0, beta: 0.0, d_cutoff: 1.0 }");
  const double dt = 1.0 / 30;
  r.set_media_time(0);
  r.set("tip", hf::Fingertip{{100, 100}, 1, 1});
  r.step();
  EXPECT_EQ(r.get<hf::Fingertip>("tip")->point, cv::Point2f(100, 100));
  r.set_media_time(dt);
  r.set("tip", hf::Fingertip{{130, 100}, 1, 1});
  r.step();
  const double a = 1.0 / (1.0 + 1.0 / (2 * CV_PI * 1.0 * dt));
  EXPECT_NEAR(r.get<hf::Fingertip>("tip")->point.x, 100 + a * 30, 1e-3);
  r.step();  // no measurement: no output
  EXPECT_EQ(r.get<hf::Fingertip>("tip"), nullptr);
  r.set_media_time(2.0);  // after a gap: starts again at the measurement
  r.set("tip", hf::Fingertip{{400, 300}, 1, 1});
  r.step();
  EXPECT_EQ(r.get<hf::Fingertip>("tip")->point, cv::Point2f(400, 300));
}

TEST(OneEuroFilter, LagsLessWhenFastWithBeta) {
  auto lag_after_ramp = [](double beta) {
    hf::NodeRunner r(
        "type: one_euro_filter\nparams: { min_cutoff: 1.0, beta: " + std::to_string(beta) + " }");
    float x = 0;
    for (int i = 0; i < 10; ++i) {
      r.set_media_time(i / 30.0);
      x = 30.f * i;  // 900 px/s
      r.set("tip", hf::Fingertip{{x, 0}, 1, 1});
      r.step();
    }
    return x - r.get<hf::Fingertip>("tip")->point.x;
  };
  EXPECT_LT(lag_after_ramp(0.05), 0.5 * lag_after_ramp(0.0));
}

}  // namespace
