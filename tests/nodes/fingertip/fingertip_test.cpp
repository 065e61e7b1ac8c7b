// The fingertip chain of the egocentric system: the region mask, the pointing fingertip on a
// drawn hand with a known tip, and the One-Euro filter against its defining equations.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <optional>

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

TEST(OneEuroFilter, MaxJumpDropsAOneFrameOutlierAndRestartsOnAConfirmedJump) {
  hf::NodeRunner r("type: one_euro_filter\nparams: { max_jump_px: 100 }");
  int frame = 0;
  auto feed = [&](float x) {
    r.set_media_time(frame++ / 30.0);
    r.set("tip", hf::Fingertip{{x, 100}, 1, 1});
    r.step();
    return r.get<hf::Fingertip>("tip");
  };
  ASSERT_NE(feed(100), nullptr);
  ASSERT_NE(feed(102), nullptr);
  EXPECT_EQ(feed(400), nullptr);  // a jump: held back
  const auto* back = feed(104);   // back near the track: the jump was an outlier
  ASSERT_NE(back, nullptr);
  EXPECT_LT(back->point.x, 110);
  EXPECT_EQ(feed(400), nullptr);  // a jump again...
  const auto* moved = feed(402);  // ...confirmed: the filter restarts there, unsmoothed
  ASSERT_NE(moved, nullptr);
  EXPECT_EQ(moved->point, cv::Point2f(402, 100));
}

// compensate: a textured background that moves as a whole (the camera turned) is warped back and
// not marked, the blob moving on its own is; match_gain: a frame brighter as a whole (automatic
// exposure) is not motion.
TEST(MotionMask, CompensatesTheCameraMotionAndTheExposure) {
  cv::Mat tex(300, 400, CV_8UC3);
  cv::RNG(5).fill(tex, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(tex, tex, {9, 9}, 3);
  cv::normalize(tex, tex, 0, 255, cv::NORM_MINMAX);
  const auto frame = [&](int shift, cv::Point blob, double gain) {
    cv::Mat f;
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, shift, 0, 1, 0);
    cv::warpAffine(tex, f, M, tex.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cv::circle(f, blob, 25, cv::Scalar(40, 60, 200), cv::FILLED);
    f.convertTo(f, CV_8U, gain);
    return f;
  };
  const auto run = [&](const std::string& params, const cv::Mat& a, const cv::Mat& b) {
    hf::NodeRunner r("type: motion_mask\nparams: { frame_gap: 1, dilate_px: 0, " + params + " }");
    r.set("image", a);
    r.step();
    r.set("image", b);
    r.step();
    return r.get<cv::Mat>("mask")->clone();
  };
  const cv::Rect background(10, 10, 120, 280);  // far from the blob
  const cv::Mat a = frame(0, {250, 150}, 1.0), b = frame(6, {300, 150}, 1.0);
  const cv::Mat off = run("compensate: false", a, b), on = run("compensate: true", a, b);
  EXPECT_GT(cv::countNonZero(off(background)), background.area() / 10);
  EXPECT_LT(cv::countNonZero(on(background)), background.area() / 100);
  EXPECT_GT(on.at<uchar>(150, 315), 0);  // where the blob is now and was not
  const cv::Mat bright = frame(0, {250, 150}, 1.25);
  const cv::Mat no_gain = run("compensate: false", a, bright);
  const cv::Mat gain = run("compensate: false, match_gain: true", a, bright);
  EXPECT_GT(cv::countNonZero(no_gain(background)), background.area() / 2);
  EXPECT_LT(cv::countNonZero(gain(background)), background.area() / 20);
}

// edge_tolerance_px: a strong still edge misregistered by 1 px (compensate off, the second frame
// shifted) differs by about its gradient and is marked at 0, not with the tolerance; a blob that
// moved 30 px is marked either way.
TEST(MotionMask, EdgeToleranceDropsAMisregisteredEdgeButKeepsAMovingBlob) {
  const auto frame = [](int edge_x, cv::Point blob) {
    cv::Mat f(240, 320, CV_8UC3, cv::Scalar(30, 30, 30));
    cv::rectangle(f, {edge_x, 0, 320 - edge_x, 120}, cv::Scalar(230, 230, 230), cv::FILLED);
    cv::circle(f, blob, 20, cv::Scalar(60, 110, 160), cv::FILLED);  // on the dark half
    return f;
  };
  const auto run = [&](const std::string& params) {
    hf::NodeRunner r(
        "type: motion_mask\nparams: { frame_gap: 1, diff_thr: 15, dilate_px: 0, open_px: 0, "
        "compensate: false, " +
        params + " }");
    r.set("image", frame(100, {60, 180}));
    r.step();
    r.set("image", frame(101, {90, 180}));  // the edge 1 px off, the blob 30 px on
    r.step();
    return r.get<cv::Mat>("mask")->clone();
  };
  const cv::Rect edge(90, 10, 20, 100);  // around the vertical edge at x = 100, off the blob
  const cv::Mat off = run("edge_tolerance_px: 0"), on = run("edge_tolerance_px: 1.5");
  EXPECT_GT(cv::countNonZero(off(edge)), 50);
  EXPECT_EQ(cv::countNonZero(on(edge)), 0);
  for (const cv::Mat& m : {off, on}) {
    EXPECT_GT(m.at<uchar>(180, 50), 0);   // left behind
    EXPECT_GT(m.at<uchar>(180, 100), 0);  // newly covered
    EXPECT_GT(m.at<uchar>(180, 45), 0);   // the blob's old rim (the edge there has moved)
  }
  // 0 is the plain threshold: the same mask as without the parameter.
  hf::NodeRunner plain(
      "type: motion_mask\nparams: { frame_gap: 1, diff_thr: 15, dilate_px: 0, open_px: 0, "
      "compensate: false }");
  plain.set("image", frame(100, {60, 180}));
  plain.step();
  plain.set("image", frame(101, {90, 180}));
  plain.step();
  EXPECT_EQ(cv::countNonZero(*plain.get<cv::Mat>("mask") != off), 0);
}

TEST(MotionMask, MarksWhatMovedAndNotTheStillBackground) {
  hf::NodeRunner r(
      "type: motion_mask\nparams: { frame_gap: 1, diff_thr: 15, dilate_px: 0, open_px: 0, "
      "compensate: false }");
  cv::Mat a(240, 320, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::rectangle(a, {20, 20, 60, 60}, cv::Scalar(30, 30, 30), cv::FILLED);  // still
  cv::Mat b = a.clone();
  cv::circle(a, {200, 120}, 20, cv::Scalar(60, 80, 120), cv::FILLED);  // the moving blob
  cv::circle(b, {230, 120}, 20, cv::Scalar(60, 80, 120), cv::FILLED);
  r.set("image", a);
  r.step();
  EXPECT_EQ(cv::countNonZero(r.get<cv::Mat>("mask")->clone()), 0);  // no older frame yet
  r.set("image", b);
  r.step();
  const cv::Mat m = r.get<cv::Mat>("mask")->clone();
  EXPECT_GT(m.at<uchar>(120, 185), 0);  // left behind
  EXPECT_GT(m.at<uchar>(120, 245), 0);  // newly covered
  EXPECT_EQ(cv::countNonZero(m(cv::Rect(0, 0, 120, 240))), 0);
  // A wrongly typed image is an error naming the port.
  r.set("image", cv::Mat(240, 320, CV_16UC1, cv::Scalar(0)));
  EXPECT_THROW(r.step(), hf::RuntimeError);
}

}  // namespace

// tip_tracker on a textured view that moves by a known (3, 2) px per frame: a missing or jumped
// detection is replaced by the tracked point (which follows the texture), a detection near the
// track confirms it, `confirm` detections in a row away from it restart it there, and after
// max_coast frames without a detection the track ends.
TEST(TipTracker, BridgesMissedAndJumpedDetectionsByTrackingThePoint) {
  cv::Mat tex(480, 640, CV_8UC3);
  cv::RNG(7).fill(tex, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(tex, tex, {7, 7}, 2);
  const cv::Point2f motion(3, 2);
  hf::NodeRunner r(
      "type: tip_tracker\nparams: { gate_px: 20, max_coast: 4, confirm: 3, "
      "coast_confidence: 0.5 }");
  int frame = 0;
  auto step = [&](std::optional<cv::Point2f> detection) {
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, motion.x * frame, 0, 1, motion.y * frame);
    cv::Mat f;
    cv::warpAffine(tex, f, M, tex.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    ++frame;
    r.set("image", f);
    if (detection) r.set("tip", hf::Fingertip{*detection, 1, 1});
    r.step();
    return r.get<hf::Fingertip>("tip");
  };
  const cv::Point2f p0(200, 150);
  const auto* t = step(p0);  // the first detection starts the track
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->point, p0);
  EXPECT_EQ(t->confidence, 1.f);
  t = step(std::nullopt);  // missed: the tracked point, where the texture went
  ASSERT_NE(t, nullptr);
  EXPECT_LT(cv::norm(t->point - (p0 + motion)), 0.5);
  EXPECT_EQ(t->confidence, 0.5f);
  t = step(cv::Point2f(500, 400));  // a jump: the tracked point again
  ASSERT_NE(t, nullptr);
  EXPECT_LT(cv::norm(t->point - (p0 + 2 * motion)), 0.5);
  const cv::Point2f near = p0 + 3 * motion + cv::Point2f(5, 0);
  t = step(near);  // near the track: the detection, as detected
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->point, near);
  EXPECT_EQ(t->confidence, 1.f);
  // Three detections in a row away from the track and near each other: a new track.
  t = step(cv::Point2f(500, 400));
  ASSERT_NE(t, nullptr);
  EXPECT_LT(cv::norm(t->point - (near + motion)), 0.5);
  t = step(cv::Point2f(502, 401));
  ASSERT_NE(t, nullptr);
  EXPECT_LT(cv::norm(t->point - (near + 2 * motion)), 0.5);
  t = step(cv::Point2f(504, 402));
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->point, cv::Point2f(504, 402));
  // No detection: max_coast (4) tracked frames, then nothing.
  for (int i = 1; i <= 4; ++i) {
    t = step(std::nullopt);
    ASSERT_NE(t, nullptr) << i;
    EXPECT_LT(cv::norm(t->point - (cv::Point2f(504, 402) + float(i) * motion)), 0.5) << i;
  }
  EXPECT_EQ(step(std::nullopt), nullptr);
  EXPECT_EQ(step(std::nullopt), nullptr);  // ended: no point to track
  t = step(cv::Point2f(100, 100));         // the next detection starts a track again
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->point, cv::Point2f(100, 100));
}

TEST(TipTracker, RejectsAnImageItCannotTrackOn) {
  hf::NodeRunner r("type: tip_tracker");
  r.set("image", cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)));
  EXPECT_THROW(r.step(), hf::RuntimeError);
  hf::NodeRunner empty("type: tip_tracker");
  empty.set("image", cv::Mat());
  EXPECT_THROW(empty.step(), std::exception);
}
