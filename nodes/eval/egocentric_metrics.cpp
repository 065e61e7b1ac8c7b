#include "nodes/eval/egocentric_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <string>

#include "nodes/gesture/gesture_types.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::eval {
namespace {

template <class T>
const T* get(const std::map<std::string, Packet>& f, const std::string& key) {
  auto it = f.find(key);
  return it == f.end() ? nullptr : it->second.get_if<T>();
}

}  // namespace

double upper_median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

void score_swipes(const Collected& c, SwipeScore& s, std::ostream* log) {
  constexpr double kLate = 0.3;
  struct Span {
    double t0 = 1e18, t1 = -1e18;
    std::string dir;
    std::vector<std::string> events;
  };
  std::map<int, Span> spans;
  std::vector<const SwipeEvent*> events;
  for (const auto& f : c) {
    const auto* t = get<synth::GroundTruth>(f, "camera.truth");
    if (t && t->gesture_index >= 0 && t->gesture.rfind("swipe_", 0) == 0) {
      Span& sp = spans[t->gesture_index];
      sp.t0 = std::min(sp.t0, t->time_s);
      sp.t1 = std::max(sp.t1, t->time_s);
      sp.dir = t->gesture.substr(6);
    }
    if (const auto* e = get<SwipeEvent>(f, "swipe.event")) events.push_back(e);
    if (t) s.minutes = std::max(s.minutes, t->time_s / 60.0);
  }
  for (const auto* e : events) {
    bool matched = false;
    for (auto& [i, sp] : spans)
      if (e->time_s >= sp.t0 && e->time_s <= sp.t1 + kLate)
        sp.events.push_back(e->direction), matched = true;
    s.stray_events += !matched;
    if (log && !matched)
      *log << "egocentric:   stray event '" << e->direction << "' at " << e->time_s << " s\n";
  }
  for (const auto& [i, sp] : spans) {
    ++s.swipes;
    s.correct += sp.events.size() == 1 && sp.events[0] == sp.dir;
  }
}

void add_errors(const Collected& c, std::vector<double>& corner_err, std::vector<double>& tip_err,
                int& region_frames, int& tip_frames, int& tip_truth_frames) {
  for (const auto& f : c) {
    const auto* t = get<synth::GroundTruth>(f, "camera.truth");
    if (!t) continue;
    const auto* r = get<ScreenQuad>(f, "roi.region");
    if (r && t->screen_visible) {
      ++region_frames;
      for (int i = 0; i < 4; ++i)
        corner_err.push_back(cv::norm(cv::Point2d(r->corners[i]) - t->screen_corners[i]));
    }
    const cv::Point2d truth_tip = t->fingers[1].joints2d[3];
    ScreenQuad truth_quad;
    for (int i = 0; i < 4; ++i) truth_quad.corners[i] = cv::Point2f(t->screen_corners[i]);
    const bool tip_expected = t->screen_visible && t->hand_present && t->fingers[1].visible &&
                              truth_quad.contains(cv::Point2f(truth_tip));
    tip_truth_frames += tip_expected;
    const auto* tip = get<Fingertip>(f, "tip.tip");
    if (tip && tip_expected) {
      ++tip_frames;
      tip_err.push_back(cv::norm(cv::Point2d(tip->point) - truth_tip));
    }
  }
}

}  // namespace hf::eval
