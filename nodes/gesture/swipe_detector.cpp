#include "nodes/gesture/swipe_detector.hpp"

#include <cmath>
#include <map>
#include <optional>

#include "core/registry.hpp"
#include "nodes/gesture/gesture_types.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec SwipeDetector::spec() {
  return SpecBuilder<SwipeDetector>("swipe_detector", "gesture")
      .flush_at_end()
      .summary(
          "Swipe left/right/up/down: a continuous, dominant-axis fingertip displacement "
          "relative to the region size within a time window; one event per swipe.")
      .reference("002_... (ESP32 first-person system), Sec. III-D")
      .input<Fingertip>("tip", "the (smoothed) fingertip")
      .optional_input<ScreenQuad>("region", "the region of interest (sets the scale)")
      .output<SwipeEvent>("event", "a swipe, on the frame it is recognised")
      .param(&Params::window_s, "window_s", "the track considered (s)", 0.01, 10)
      .param(&Params::min_displacement, "min_displacement",
             "net displacement as a fraction of the region side", 0, 10)
      .param(&Params::dominance, "dominance", "along / across the axis at least", 1, 100)
      .param(&Params::straightness, "straightness", "net / path length along the axis at least", 0,
             1)
      .param(&Params::refractory_s, "refractory_s", "no event for this long after one (s)", 0, 10)
      .param(&Params::return_suppress_s, "return_suppress_s",
             "ignore a swipe opposite to the last one for this long: the hand's return (s)", 0, 10)
      .param(&Params::max_gap_s, "max_gap_s", "a gap without fingertip this long breaks the track",
             0, 10)
      .param(&Params::max_step, "max_step",
             "a step between two samples longer than this fraction of the region side is a lost "
             "track, not a motion: the track restarts there (0 = off)",
             0, 10)
      .param(&Params::settle_s, "settle_s",
             "judge a stroke only once it is over: the tip at rest this long, or lost (s; 0 = "
             "judge while moving)",
             0, 10)
      .param(&Params::rest, "rest",
             "at rest: within this fraction of the region side over settle_s", 0, 1)
      .param(&Params::shape_hold_s, "shape_hold_s",
             "hold an event this long; dropped if the tip turns into a perpendicular stroke (a "
             "shape's next side) meanwhile (s; 0 = off)",
             0, 10)
      .param(&Params::shape_turn, "shape_turn",
             "shape_hold_s: the move across the event's axis, x the side, that makes it a shape", 0,
             10)
      .param(&Params::shape_quiet_s, "shape_quiet_s",
             "shape_hold_s: no events for this long after a shape's side (s)", 0, 100)
      .param(&Params::ref_width, "ref_width", "scale without a region: width (px)", 1, 1e5)
      .param(&Params::ref_height, "ref_height", "scale without a region: height (px)", 1, 1e5)
      .example(
          "- id: swipe\n  type: swipe_detector\n  inputs: { tip: tip.tip, region: roi.region }\n"
          "  params: { window_s: 0.3, min_displacement: 0.25, refractory_s: 0.4 }")
      .build();
}

void SwipeDetector::reset() {
  track_.clear();
  settled_ = false;
  pending_.reset();
  quiet_until_ = -1e9;
  last_direction_.clear();
  last_event_t_ = -1e9;
}

std::optional<SwipeEvent> SwipeDetector::judge(double t, double w, double h) {
  if (track_.size() < 2 || t - last_event_t_ < p_.refractory_s) return std::nullopt;
  // Normalised so that 1 = the region's side: a swipe's size, not its pixels, decides.
  const cv::Point2f net = track_.back().p - track_.front().p;
  const double nx = net.x / w, ny = net.y / h;
  const bool horizontal = std::abs(nx) >= std::abs(ny);
  const double along = horizontal ? nx : ny, across = horizontal ? ny : nx;
  if (std::abs(along) < p_.min_displacement || std::abs(along) < p_.dominance * std::abs(across))
    return std::nullopt;
  double path = 0;
  for (size_t i = 1; i < track_.size(); ++i) {
    const cv::Point2f d = track_[i].p - track_[i - 1].p;
    path += horizontal ? std::abs(d.x) / w : std::abs(d.y) / h;
  }
  if (std::abs(along) < p_.straightness * path) return std::nullopt;

  SwipeEvent e;
  e.direction = horizontal ? (along < 0 ? "left" : "right") : (along < 0 ? "up" : "down");
  static const std::map<std::string, std::string> kOpposite = {
      {"left", "right"}, {"right", "left"}, {"up", "down"}, {"down", "up"}};
  if (!last_direction_.empty() && kOpposite.at(last_direction_) == e.direction &&
      t - last_event_t_ < p_.return_suppress_s) {
    track_.clear();  // the stroke back to where the swipe began
    return std::nullopt;
  }
  last_direction_ = e.direction;
  e.time_s = t;
  e.duration_s = track_.back().t - track_.front().t;
  // When the tip stopped: the first sample of the rest it came to (within rest x the side of
  // where it is now); the last sample when the stroke was cut short.
  e.stroke_end_s = track_.back().t;
  for (auto it = track_.rbegin(); it != track_.rend(); ++it) {
    if (std::abs(it->p.x - track_.back().p.x) > p_.rest * w ||
        std::abs(it->p.y - track_.back().p.y) > p_.rest * h)
      break;
    e.stroke_end_s = it->t;
  }
  e.start = track_.front().p;
  e.end = track_.back().p;
  e.displacement = std::abs(along);
  last_event_t_ = t;
  track_.clear();
  return e;
}

// An event judged at t: emitted now, or held (shape_hold_s), or dropped (after a shape).
void SwipeDetector::offer(ProcessContext& ctx, SwipeEvent e, double t) {
  if (p_.shape_hold_s <= 0) return ctx.emit("event", std::move(e));
  if (t < quiet_until_) {
    quiet_until_ = t + p_.shape_quiet_s;
    return;
  }
  pending_ = std::move(e);
  pending_t_ = t;
}

// The held event, at t with this frame's tip (null: none): dropped when the tip turned across
// its axis (a shape), emitted when held long enough or at the end of the stream.
void SwipeDetector::check_pending(ProcessContext& ctx, double t, const cv::Point2f* tip) {
  if (!pending_) return;
  if (tip) {
    const cv::Point2f d = *tip - pending_->end;
    const bool horizontal = pending_->direction == "left" || pending_->direction == "right";
    const double along = horizontal ? d.x / last_w_ : d.y / last_h_;
    const double across = horizontal ? d.y / last_h_ : d.x / last_w_;
    const bool withdraws = horizontal && d.y > 0;  // down towards the arm: the hand leaving
    if (!withdraws && std::abs(across) > p_.shape_turn && std::abs(across) > std::abs(along)) {
      pending_.reset();
      quiet_until_ = t + p_.shape_quiet_s;
      return;
    }
  }
  if (t - pending_t_ >= p_.shape_hold_s || ctx.flushing()) {
    ctx.emit("event", std::move(*pending_));
    pending_.reset();
  }
}

void SwipeDetector::break_track(ProcessContext& ctx, double t) {
  // With settle_s, a stroke that ends by leaving the view (or the region) is judged as it stands.
  if (p_.settle_s > 0 && !track_.empty() && !settled_)
    if (auto e = judge(t, last_w_, last_h_)) offer(ctx, std::move(*e), t);
  track_.clear();
  settled_ = false;
}

void SwipeDetector::process(ProcessContext& ctx) {
  const double t = ctx.timestamp().media_time_s;
  if (ctx.flushing()) {  // the stream ended: a stroke still open is judged as it stands
    if (!track_.empty()) break_track(ctx, t);
    check_pending(ctx, t, nullptr);
    return;
  }
  const auto* tip = ctx.get<Fingertip>("tip");
  check_pending(ctx, t, tip ? &tip->point : nullptr);
  const auto* region = ctx.get<ScreenQuad>("region");
  if (!tip || (region && !region->contains(tip->point))) {
    if (!track_.empty() && t - track_.back().t > p_.max_gap_s) break_track(ctx, t);
    return;
  }
  if (!track_.empty() && t - track_.back().t > p_.max_gap_s) break_track(ctx, t);
  const double w = region ? region->width() : p_.ref_width;
  const double h = region ? region->height() : p_.ref_height;
  if (!track_.empty() && p_.max_step > 0) {
    const cv::Point2f step = tip->point - track_.back().p;
    if (std::abs(step.x) > p_.max_step * w || std::abs(step.y) > p_.max_step * h)
      break_track(ctx, t);
  }
  last_w_ = w, last_h_ = h;
  track_.push_back({t, tip->point});
  while (track_.size() > 1 && t - track_.front().t > p_.window_s) track_.pop_front();
  if (p_.settle_s > 0) {
    // The stroke is over when the tip has stayed within rest x the side of where it is now for
    // settle_s (a track shorter than that has not settled yet).
    // Judged once, when it comes to rest: while the tip stays there the window slides past the
    // stroke's beginning, and what is left of it is not the stroke.
    if (t - track_.front().t < p_.settle_s) return;
    for (auto it = track_.rbegin(); it != track_.rend() && t - it->t <= p_.settle_s; ++it)
      if (std::abs(it->p.x - tip->point.x) > p_.rest * w ||
          std::abs(it->p.y - tip->point.y) > p_.rest * h) {
        settled_ = false;
        return;
      }
    if (settled_) return;
    settled_ = true;
  }
  if (auto e = judge(t, w, h)) offer(ctx, std::move(*e), t);
}

HF_REGISTER_NODE(SwipeDetector)

}  // namespace hf::nodes
