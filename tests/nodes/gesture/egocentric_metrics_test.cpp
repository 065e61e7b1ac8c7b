// The egocentric evaluation's scoring (nodes/eval/egocentric_metrics.hpp) on hand-made frames
// whose right answers are known: swipes matched to their scripted spans, stray events, corner
// and fingertip errors of chosen offsets.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "nodes/eval/egocentric_metrics.hpp"
#include "nodes/gesture/gesture_types.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::eval {
namespace {

using synth::GroundTruth;

Packet pk(auto value) {
  return Packet::make(std::move(value), Timestamp{});
}

// A frame at time t of scripted gesture `gesture` (index -1: none).
std::map<std::string, Packet> frame(double t, const std::string& gesture, int index) {
  GroundTruth g;
  g.egocentric = true;
  g.time_s = t;
  g.gesture = gesture;
  g.gesture_index = index;
  return {{"camera.truth", pk(g)}};
}

void add_event(std::map<std::string, Packet>& f, const std::string& dir, double t) {
  SwipeEvent e;
  e.direction = dir;
  e.time_s = t;
  f["swipe.event"] = pk(e);
}

TEST(EgocentricMetrics, UpperMedianIsTheElementAtHalf) {
  EXPECT_EQ(upper_median({4, 1, 3, 2}), 3);  // not 2.5: the upper of the two middle values
  EXPECT_EQ(upper_median({7}), 7);
  EXPECT_EQ(upper_median({5, 1, 9}), 5);
  EXPECT_TRUE(std::isnan(upper_median({})));
}

// Two scripted swipes (left over 1.0-1.5 s, up over 3.0-3.4 s) at 10 frames a second:
//   left: one event "left" 0.3 s after its end (the recognition delay): correct;
//   up: two events ("up" and "down") inside it: not correct (exactly one is asked);
//   an event at 5.0 s and one just beyond the left swipe's delay (1.81 s): stray.
TEST(EgocentricMetrics, SwipesMatchTheirSpansAndOthersAreStray) {
  Collected c;
  for (int i = 0; i <= 60; ++i) {
    const double t = 0.1 * i;
    if (t >= 1.0 - 1e-9 && t <= 1.5 + 1e-9)
      c.push_back(frame(t, "swipe_left", 0));
    else if (t >= 3.0 - 1e-9 && t <= 3.4 + 1e-9)
      c.push_back(frame(t, "swipe_up", 1));
    else
      c.push_back(frame(t, "none", -1));
  }
  add_event(c[18], "left", 1.8);  // 1.5 + 0.3: inside the delay
  add_event(c[31], "up", 3.1);
  add_event(c[32], "down", 3.2);
  add_event(c[50], "right", 5.0);  // no swipe
  add_event(c[19], "left", 1.81);  // 0.31 s after the end
  SwipeScore s;
  std::ostringstream log;
  score_swipes(c, s, &log);
  EXPECT_EQ(s.swipes, 2);
  EXPECT_EQ(s.correct, 1);
  EXPECT_EQ(s.stray_events, 2);
  EXPECT_NEAR(s.minutes, 6.0 / 60, 1e-12);
  EXPECT_NE(log.str().find("stray event 'right' at 5 s"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("stray event 'left' at 1.81 s"), std::string::npos) << log.str();
  // Scores add up over runs: the same frames again double every count.
  score_swipes(c, s, nullptr);
  EXPECT_EQ(s.swipes, 4);
  EXPECT_EQ(s.correct, 2);
  EXPECT_EQ(s.stray_events, 4);
  // A swipe in the wrong direction is not correct; a non-swipe gesture is no span.
  Collected d = {frame(0.0, "swipe_right", 0), frame(0.1, "swipe_right", 0),
                 frame(0.2, "circle", 1)};
  add_event(d[1], "left", 0.1);
  SwipeScore w;
  score_swipes(d, w, nullptr);
  EXPECT_EQ(w.swipes, 1);
  EXPECT_EQ(w.correct, 0);
  EXPECT_EQ(w.stray_events, 0);
}

// The screen 100x60 px at (200, 100); the region shifted by (3, 4): every corner 5 px off; the
// tip found 6, 8 px from the true index tip: 10 px.
TEST(EgocentricMetrics, CornerAndTipErrorsOfKnownOffsets) {
  GroundTruth g;
  g.egocentric = true;
  g.hand_present = true;
  g.screen_visible = true;
  g.screen_corners = {cv::Point2d(200, 100), cv::Point2d(300, 100), cv::Point2d(300, 160),
                      cv::Point2d(200, 160)};
  g.fingers[1].visible = true;
  g.fingers[1].joints2d[3] = {250, 130};  // inside the screen
  ScreenQuad region;
  for (int i = 0; i < 4; ++i)
    region.corners[i] = cv::Point2f(g.screen_corners[i]) + cv::Point2f(3, 4);
  Fingertip tip;
  tip.point = {256, 138};

  Collected c;
  c.push_back({{"camera.truth", pk(g)}, {"roi.region", pk(region)}, {"tip.tip", pk(tip)}});
  // No tip found where one was expected: counted as expected, no error.
  c.push_back({{"camera.truth", pk(g)}, {"roi.region", pk(region)}});
  // The true tip outside the screen: no tip expected, a found one not scored.
  GroundTruth outside = g;
  outside.fingers[1].joints2d[3] = {150, 130};
  c.push_back({{"camera.truth", pk(outside)}, {"tip.tip", pk(tip)}});
  // No lit screen: its region is not scored and no tip is expected.
  GroundTruth dark = g;
  dark.screen_visible = false;
  c.push_back({{"camera.truth", pk(dark)}, {"roi.region", pk(region)}, {"tip.tip", pk(tip)}});
  // A frame without truth counts for nothing.
  c.push_back({{"roi.region", pk(region)}, {"tip.tip", pk(tip)}});

  std::vector<double> corner_err, tip_err;
  int regions = 0, tips = 0, expected = 0;
  add_errors(c, corner_err, tip_err, regions, tips, expected);
  EXPECT_EQ(regions, 2);
  ASSERT_EQ(corner_err.size(), 8u);
  for (double e : corner_err) EXPECT_NEAR(e, 5.0, 1e-6);
  EXPECT_EQ(expected, 2);
  EXPECT_EQ(tips, 1);
  ASSERT_EQ(tip_err.size(), 1u);
  EXPECT_NEAR(tip_err[0], 10.0, 1e-6);
}

}  // namespace
}  // namespace hf::eval
