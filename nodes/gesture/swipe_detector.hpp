// swipe_detector: swipe commands from the fingertip track (002_..., Sec. III-D: "a leftward swipe
// gesture, detected as a continuous horizontal displacement of the index fingertip across
// successive frames"; public code: a cooldown of 0.4 s, the dominant axis gives the direction,
// the tip must lie inside the screen box). A serial node keeping the track of the last window_s
// seconds (media time). A swipe is recognised when, within that window,
//   - the net displacement along one axis is at least min_displacement x the region's side along
//     that axis (its width for left/right, its height for up/down; without a region, the
//     reference frame size), so the rule does not depend on the distance to the screen;
//   - that axis dominates: |along| >= dominance x |across|;
//   - the motion is continuous: |net along| >= straightness x the path length along the axis
//     (a finger going back and forth is no swipe).
// One event per swipe: the track is cleared on an event and no event follows for refractory_s.
// The hand's return to where it began is a motion as fast as a slow swipe; a swipe opposite to
// the last event within return_suppress_s is taken for that return stroke and dropped (off by
// default: on the synthetic swipes, 1.2 s cut stray events from 7 to 4 but lost 2 of 24 swipes,
// suppressed after an unsuppressed stray).
// With settle_s > 0 a swipe is a stroke: it is judged once, when it is over: when the tip has
// stayed within rest x the region's side for settle_s, or when the track breaks (the finger
// leaves the view or the region); the window then spans the stroke and its rest. A finger
// drawing a shape (a square's sides, a star's strokes) turns without settling, so the window
// holds two sides and fails the dominance or straightness test (a shape's last side, when it
// fills the window and ends at rest, still counts). A stroke still open when the stream ends is
// judged on the flush frame (the engine's end-of-stream call), as if the track broke there.
// 0 (the default) judges the moving track on every frame, as before.
// A gap without fingertip longer than max_gap_s, or a tip outside the region, clears the track;
// so does, with max_step > 0, a jump between two samples longer than max_step x the region's side
// along either axis: a finger does not cross a large part of the view in one frame, a detector
// switching to another skin blob does (a real-video false alarm otherwise).
//
// With shape_hold_s > 0 an event is held that long before it is emitted: a finger drawing a
// square settles at each corner, so each side is a stroke of its own, but it goes on at once
// into the next side, at a right angle; a swipe is followed by a rest, by the stroke back or by
// the hand withdrawing. When, while held, the tip moves more than shape_turn x the side across
// the event's axis (and more across than along), the event was a shape's side and is dropped,
// and so is every event for shape_quiet_s after it (each dropped one extends that). A downward
// move after a left or right swipe does not count: that is the arm withdrawing (the egocentric
// view, the arm entering from the bottom). An event still held when the stream ends is emitted.
// Off (0) by default; it delays every event by shape_hold_s.
//
// Inputs: tip (Fingertip), region (optional ScreenQuad)   Outputs: event (SwipeEvent)
// Parameters: window_s, min_displacement, dominance, straightness, refractory_s,
//   return_suppress_s, max_gap_s, max_step, settle_s, rest, shape_hold_s, shape_turn,
//   shape_quiet_s, ref_width, ref_height
//
//   - id: swipe
//     type: swipe_detector
//     inputs: { tip: tip.tip, region: roi.region }
//     params: { window_s: 0.3, min_displacement: 0.25, refractory_s: 0.4 }
#pragma once

#include <deque>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "core/node.hpp"
#include "nodes/gesture/gesture_types.hpp"

namespace hf::nodes {

struct SwipeDetectorParams {
  double window_s = 0.3;
  double min_displacement = 0.25;
  double dominance = 2.0;
  double straightness = 0.8;
  double refractory_s = 0.4;
  double return_suppress_s = 0;
  double max_gap_s = 0.15;
  double max_step = 0;
  double settle_s = 0;
  double rest = 0.03;
  double shape_hold_s = 0, shape_turn = 0.1, shape_quiet_s = 1.5;
  double ref_width = 640, ref_height = 480;
};

class SwipeDetector final : public Node {
 public:
  using Params = SwipeDetectorParams;
  static NodeSpec spec();
  explicit SwipeDetector(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override;

 private:
  struct Sample {
    double t;
    cv::Point2f p;
  };
  std::optional<SwipeEvent> judge(double t, double w, double h);
  void break_track(ProcessContext& ctx, double t);
  void offer(ProcessContext& ctx, SwipeEvent e, double t);
  void check_pending(ProcessContext& ctx, double t, const cv::Point2f* tip);
  Params p_;
  std::optional<SwipeEvent> pending_;  // shape_hold_s: the event held, since pending_t_
  double pending_t_ = 0, quiet_until_ = -1e9;
  double last_w_ = 1, last_h_ = 1;
  bool settled_ = false;  // the track at rest has been judged
  std::deque<Sample> track_;
  double last_event_t_ = -1e9;
  std::string last_direction_;
};

}  // namespace hf::nodes
