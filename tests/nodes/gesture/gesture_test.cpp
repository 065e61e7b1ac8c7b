// swipe_detector on fingertip tracks with known swipes, and the overlay.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "core/registry.hpp"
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

// settle_s: a stroke is judged once the tip rests. Screen 400 x 250; rest 0.03 = 12 x 7.5 px.
TEST(SwipeDetector, WithSettleASlowStrokeIsOneSwipeOnceTheTipRests) {
  const std::string p = "window_s: 2.0, min_displacement: 0.3, settle_s: 0.3, rest: 0.03";
  // 0.45 of the width in 1.5 s: too slow for the 0.3 s window, a swipe for the 2 s one.
  const auto slow = swipe({280, 270}, {460, 268}, 1.5);
  EXPECT_TRUE(run_track(slow, 4).empty());
  hf::NodeRunner r("type: swipe_detector\nparams: {" + p + "}");
  std::vector<double> times;
  for (int i = 0; i / 30.0 < 4; ++i) {
    r.set_media_time(i / 30.0);
    r.set("tip", hf::Fingertip{slow(i / 30.0), 1, 1});
    r.set("region", screen());
    r.step();
    if (const auto* e = r.get<hf::SwipeEvent>("event")) {
      EXPECT_EQ(e->direction, "right");
      times.push_back(e->time_s);
      // The tip came within rest x width = 12 px of where it rests (460) at smoothstep(u) =
      // 168/180, u = 0.82, t = 1 + 0.82 x 1.5 = 2.23: that is when the stroke ended, and the
      // detector waited at least settle_s after it.
      EXPECT_NEAR(e->stroke_end_s, 2.23, 0.05);
      EXPECT_GE(e->time_s - e->stroke_end_s, 0.3 - 1e-9);
    }
  }
  ASSERT_EQ(times.size(), 1u);
  // The stroke ends at t = 2.5 (smoothstep: the last 0.1 s move under 12 px); the tip has rested
  // settle_s = 0.3 s after that, so the event comes after 2.5 and before 2.5 + 0.3 + 1 frame.
  EXPECT_GT(times[0], 2.5);
  EXPECT_LT(times[0], 2.84);
}

// Along a square's top side then down its right side at 200 px/s, from t = 1, with `pause`
// seconds at the corner; then at rest.
cv::Point2f two_sides(double t, double pause) {
  const double u = std::max(0.0, t - 1);
  if (u < 1) return {static_cast<float>(250 + 200 * u), 180};
  return {450, static_cast<float>(180 + 200 * std::clamp(u - 1 - pause, 0.0, 1.0))};
}

TEST(SwipeDetector, WithSettleTwoSidesOfAShapeWithoutARestAreNoSwipe) {
  const std::string p =
      "window_s: 2.0, min_displacement: 0.3, dominance: 3, settle_s: 0.3, rest: 0.03";
  // No rest at the corner: when the tip settles, the window holds both sides (0.35 of the width
  // across, 0.8 of the height along: under dominance 3).
  EXPECT_TRUE(run_track([](double t) { return two_sides(t, 0); }, 5, p).empty());
  // Without settle_s each side is a swipe as soon as it has moved enough.
  EXPECT_EQ(run_track([](double t) { return two_sides(t, 0); }, 5,
                      "window_s: 2.0, min_displacement: 0.3, dominance: 3"),
            (std::vector<std::string>{"right", "down"}));
  // A 0.6 s rest at the corner: two strokes, two swipes.
  EXPECT_EQ(run_track([](double t) { return two_sides(t, 0.6); }, 5, p),
            (std::vector<std::string>{"right", "down"}));
}

// A square drawn clockwise from its top-right corner (400, 180), sides of 150 px at 200 px/s,
// `pause` seconds at each corner (the screen is 400 x 250: 0.375 of the width, 0.6 of the
// height); then at rest.
cv::Point2f square(double t, double pause) {
  const cv::Point2f corner[5] = {{400, 180}, {400, 330}, {250, 330}, {250, 180}, {400, 180}};
  double u = std::max(0.0, t - 1);
  for (int side = 0; side < 4; ++side, u -= 0.75 + pause) {
    const double a = std::clamp(u / 0.75, 0.0, 1.0);
    if (u < 0.75 + pause || side == 3)
      return corner[side] + (corner[side + 1] - corner[side]) * static_cast<float>(a);
  }
  return corner[4];
}

// shape_hold_s: a square whose corners are rests long enough to settle (0.35 s > settle_s) is
// four strokes; held 0.3 s, the first side sees the tip turn into the next one and is dropped,
// and the others fall in the quiet time after it. A swipe followed by a rest, or by the hand
// withdrawing downwards, still counts, shape_hold_s later; one followed by a turn upwards does
// not.
TEST(SwipeDetector, WithShapeHoldTheSidesOfASquareAreNoSwipes) {
  const std::string p =
      "window_s: 2.0, min_displacement: 0.3, dominance: 3, settle_s: 0.3, rest: 0.03";
  const auto sq = [](double t) { return square(t, 0.35); };
  EXPECT_EQ(run_track(sq, 6, p), (std::vector<std::string>{"down", "left", "up", "right"}));
  EXPECT_EQ(run_track(sq, 6, p + ", shape_hold_s: 0.3"), std::vector<std::string>{});
  // Right, then at rest: one event, shape_hold_s after the one without it.
  const auto right = swipe({250, 270}, {450, 268}, 0.5);
  const auto event_time = [&](const std::function<std::optional<cv::Point2f>(double)>& track,
                              const std::string& params) {
    hf::NodeRunner r("type: swipe_detector\nparams: {" + params + "}");
    std::vector<double> times;
    for (int i = 0; i / 30.0 < 4; ++i) {
      r.set_media_time(i / 30.0);
      if (const auto q = track(i / 30.0)) r.set("tip", hf::Fingertip{*q, 1, 1});
      r.set("region", screen());
      r.step();
      if (const auto* e = r.get<hf::SwipeEvent>("event")) {
        EXPECT_EQ(e->direction, "right");
        times.push_back(i / 30.0);
      }
    }
    return times;
  };
  const auto plain = event_time(right, p), held = event_time(right, p + ", shape_hold_s: 0.3");
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(held.size(), 1u);
  EXPECT_NEAR(held[0] - plain[0], 0.3, 1.5 / 30);
  // Right, then 45 px (0.18 of the height) down or up at 300 px/s from t = 1.9, and gone.
  const auto turn = [&](float dir) {
    return [=](double t) -> std::optional<cv::Point2f> {
      if (t < 1.9) return right(t);
      if (t > 2.05) return std::nullopt;
      return right(t) + cv::Point2f(0, dir * static_cast<float>(300 * (t - 1.9)));
    };
  };
  EXPECT_EQ(event_time(turn(1), p + ", shape_hold_s: 0.3").size(), 1u);  // withdrawn
  EXPECT_EQ(event_time(turn(1), p).size(), 1u);
  EXPECT_TRUE(event_time(turn(-1), p + ", shape_hold_s: 0.3").empty());  // a shape's next side
  EXPECT_EQ(event_time(turn(-1), p).size(), 1u);
}

TEST(SwipeDetector, WithSettleAStrokeLeavingTheViewIsJudgedWhenTheTrackBreaks) {
  const std::string p = "window_s: 2.0, min_displacement: 0.3, settle_s: 0.3, rest: 0.03";
  // Up by 0.6 of the height in 0.6 s, then the tip is gone (no fingertip) before it can rest.
  hf::NodeRunner r("type: swipe_detector\nparams: {" + p + "}");
  std::vector<std::string> dirs;
  const auto up = swipe({400, 380}, {400, 230}, 0.6);
  for (int i = 0; i / 30.0 < 3; ++i) {
    const double t = i / 30.0;
    r.set_media_time(t);
    if (t < 1.55) r.set("tip", hf::Fingertip{up(t), 1, 1});
    r.set("region", screen());
    r.step();
    if (const auto* e = r.get<hf::SwipeEvent>("event")) dirs.push_back(e->direction);
  }
  EXPECT_EQ(dirs, std::vector<std::string>{"up"});
}

// The stream ends while the stroke still moves: the flush frame judges it, once.
TEST(SwipeDetector, WithSettleAStrokeOpenAtTheEndOfTheStreamIsJudgedOnTheFlushFrame) {
  const std::string p = "window_s: 2.0, min_displacement: 0.3, settle_s: 0.3, rest: 0.03";
  const auto left = swipe({460, 300}, {260, 300}, 0.6);
  for (const bool flush : {false, true}) {
    hf::NodeRunner r("type: swipe_detector\nparams: {" + p + "}");
    std::vector<std::string> dirs;
    for (int i = 0; i / 30.0 < 1.5; ++i) {  // the stroke runs from t = 1 to 1.6: still moving
      r.set_media_time(i / 30.0);
      r.set("tip", hf::Fingertip{left(i / 30.0), 1, 1});
      r.set("region", screen());
      r.step();
      if (const auto* e = r.get<hf::SwipeEvent>("event")) dirs.push_back(e->direction);
    }
    EXPECT_TRUE(dirs.empty());
    if (!flush) continue;
    r.step_flush();
    const auto* e = r.get<hf::SwipeEvent>("event");
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->direction, "left");
    EXPECT_NEAR(e->time_s, 44 / 30.0, 1e-9);  // the last frame's media time
  }
  EXPECT_TRUE(hf::Registry::global().find("swipe_detector")->flush);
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
