// swipe_detector on fingertip tracks with known swipes, and the overlay.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/gesture/gesture_types.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/types/hand_types.hpp"

namespace {

hf::ScreenQuad screen() {
  hf::ScreenQuad q;
  q.image_size = {800, 600};
  q.corners = {{{200, 150}, {600, 150}, {600, 400}, {200, 400}}};  // 400 x 250
  return q;
}

// Feeds a 30 fps track (seconds -> position) for `seconds`; returns the events' directions.
std::vector<std::string> run_track(const std::function<cv::Point2f(double)>& track, double seconds,
                                   const std::string& params = "") {
  hf::NodeRunner r("type: swipe_detector\nparams: {" + params + "}");
  std::vector<std::string> dirs;
  for (int i = 0; i / 30.0 < seconds; ++i) {
    const double t = i / 30.0;
    r.set_media_time(t);
    r.set("tip", hf::Fingertip{track(t), 1, 1});
    r.set("region", screen());
    r.step();
    if (const auto* e = r.get<hf::SwipeEvent>("event")) dirs.push_back(e->direction);
  }
  return dirs;
}

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// Hovers at `from`, moves to `to` in `dur` seconds starting at t = 1, then hovers.
std::function<cv::Point2f(double)> swipe(cv::Point2f from, cv::Point2f to, double dur) {
  return
      [=](double t) { return from + (to - from) * static_cast<float>(smoothstep((t - 1) / dur)); };
}

TEST(SwipeDetector, OneEventPerSwipeInTheRightDirection) {
  EXPECT_EQ(run_track(swipe({500, 270}, {330, 275}, 0.3), 3), std::vector<std::string>{"left"});
  EXPECT_EQ(run_track(swipe({300, 270}, {480, 262}, 0.2), 3), std::vector<std::string>{"right"});
  EXPECT_EQ(run_track(swipe({400, 360}, {405, 250}, 0.3), 3), std::vector<std::string>{"up"});
  EXPECT_EQ(run_track(swipe({400, 180}, {398, 290}, 0.35), 3), std::vector<std::string>{"down"});
}

TEST(SwipeDetector, HoverTremorAndSlowDriftAreNoSwipes) {
  // +-6 px tremor at 7 Hz.
  EXPECT_TRUE(
      run_track([](double t) { return cv::Point2f(400 + 6 * std::sin(44 * t), 270); }, 5).empty());
  // 0.4 of the width in 2 s.
  EXPECT_TRUE(run_track(swipe({300, 270}, {460, 270}, 2.0), 4).empty());
  // A large but diagonal move: no dominant axis.
  EXPECT_TRUE(run_track(swipe({300, 200}, {420, 280}, 0.25), 3).empty());
}

TEST(SwipeDetector, BackAndForthIsNotContinuous) {
  // 0.3 of the width net, but shaking +-40 px on the way.
  auto shaky = [](double t) {
    return cv::Point2f(static_cast<float>(300 + 120 * smoothstep(t - 1) + 40 * std::sin(60 * t)),
                       270);
  };
  EXPECT_TRUE(run_track(shaky, 3, "window_s: 1.0").empty());
}

TEST(SwipeDetector, RefractoryPeriodSuppressesAQuickSecondSwipe) {
  auto two = [](double t) {
    const cv::Point2f a = swipe({500, 270}, {330, 270}, 0.2)(t);
    return t < 1.3 ? a : swipe({330, 270}, {500, 270}, 0.2)(t - 0.3);
  };
  // The second is opposite and 0.3 s later: a return stroke unless that suppression is off.
  EXPECT_EQ(run_track(two, 3, "refractory_s: 0.4").size(), 2u);
  EXPECT_EQ(run_track(two, 3, "refractory_s: 0.4, return_suppress_s: 1.2").size(), 1u);
  EXPECT_EQ(run_track(two, 3, "refractory_s: 2.0").size(), 1u);
}

TEST(SwipeDetector, ASwipeInTheSameDirectionAfterTheRefractoryPeriodCounts) {
  auto two = [](double t) {
    return t < 1.8 ? swipe({500, 270}, {330, 270}, 0.2)(t)
                   : swipe({500, 270}, {330, 270}, 0.2)(t - 1);
  };
  EXPECT_EQ(run_track(two, 3.5, "return_suppress_s: 1.2"),
            (std::vector<std::string>{"left", "left"}));
}

TEST(SwipeDetector, ATipOutsideTheRegionBreaksTheTrack) {
  // The same left swipe, but passing below the screen.
  EXPECT_TRUE(run_track(swipe({500, 450}, {330, 450}, 0.3), 3).empty());
}

TEST(SwipeDetector, AJumpLongerThanMaxStepIsALostTrackNotASwipe) {
  // The tip sits on one blob, then the detector switches to another 0.5 of the width away.
  auto jump = [](double t) { return cv::Point2f(t < 1 ? 500.f : 300.f, 270.f); };
  EXPECT_EQ(run_track(jump, 2), std::vector<std::string>{"left"});  // a 1-frame "swipe"
  EXPECT_TRUE(run_track(jump, 2, "max_step: 0.15").empty());
  // A real swipe moves 0.42 of the width in 0.3 s: about 0.05 per frame, under max_step.
  EXPECT_EQ(run_track(swipe({500, 270}, {330, 275}, 0.3), 3, "max_step: 0.15"),
            std::vector<std::string>{"left"});
}

TEST(SwipeOverlay, DrawsRegionTipAndEvent) {
  cv::Mat img(600, 800, CV_8UC3, cv::Scalar(0, 0, 0));
  hf::NodeRunner r("type: swipe_overlay");
  r.set("image", img);
  r.set("region", screen());
  r.set("tip", hf::Fingertip{{400, 270}, 1, 1});
  hf::SwipeEvent e;
  e.direction = "left";
  e.start = {500, 270};
  e.end = {330, 270};
  r.set("event", e);
  r.step();
  const cv::Mat& out = r.output("image").get<cv::Mat>();
  EXPECT_EQ(out.at<cv::Vec3b>(150, 400), cv::Vec3b(0, 255, 0));  // the region's top edge
  EXPECT_GT(cv::countNonZero(out.reshape(1)), 1000);
  EXPECT_EQ(cv::countNonZero(img.reshape(1)), 0);  // the input is untouched
}

}  // namespace
