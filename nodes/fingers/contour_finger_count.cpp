#include "nodes/fingers/contour_finger_count.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec ContourFingerCount::spec() {
  return SpecBuilder<ContourFingerCount>("contour_finger_count", "fingers")
      .summary(
          "Extended fingers of each hand box's silhouette: narrow protrusions past a circle "
          "around the palm (distance-transform centre); thumb by its angle off the hand axis.")
      .reference("palm by distance transform: Lack 2014, Sec. 4.3; issue 23")
      .input<cv::Mat>("mask", "8UC1 hand mask", {"8UC1"})
      .input<HandBoxes>("boxes", "one box per hand (empty = no hand)")
      .output<FingerCounts>("counts", "per hand: count, which fingers, tips; empty = no hand")
      .param(&Params::min_area_px, "min_area_px", "smallest hand contour (px^2)", 0, 1e8)
      .param(&Params::circle_ratio, "circle_ratio",
             "fingers reach past this x the palm radius from the palm centre", 1, 5)
      .param(&Params::min_width, "min_width",
             "narrowest finger where it crosses the circle (x palm radius)", 0, 5)
      .param(&Params::max_width, "max_width",
             "widest finger where it crosses the circle (x palm radius; wider = wrist)", 0, 10)
      .param(&Params::valley_depth, "valley_depth",
             "fingers side by side: a tip stands out this much (x palm radius) from the notches "
             "beside it",
             0.01, 5)
      .param(&Params::thumb_angle_deg, "thumb_angle_deg",
             "a thumb lies at least this far off the hand axis", 0, 180)
      .param(&Params::thumb_gap_deg, "thumb_gap_deg",
             "... with no other tip within this angle of it", 0, 180)
      .parallel()
      .example(
          "- id: count\n  type: contour_finger_count\n  inputs: { mask: skin.mask, boxes: "
          "boxes.boxes }\n  params: { circle_ratio: 1.8, min_width: 0.25, max_width: 1.0 }")
      .build();
}

ContourFingerCount::ContourFingerCount(const Params& p) : p_(p) {
  if (p_.min_width > p_.max_width)
    throw ConfigError("contour_finger_count: min_width must not exceed max_width");
}

namespace {

double angle_of(cv::Point2d v) {
  return std::atan2(v.y, v.x) * 180 / std::numbers::pi;
}

// a - b wrapped into (-180, 180].
double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

}  // namespace

FingerCount count_fingers_on_contour(const std::vector<cv::Point>& contour, cv::Size size,
                                     const ContourFingerCountParams& p) {
  FingerCount out;
  out.box = cv::boundingRect(contour);
  // The palm: the largest inscribed circle of the filled contour (in its bounding box).
  cv::Mat fill = cv::Mat::zeros(out.box.size() + cv::Size(2, 2), CV_8UC1);
  cv::drawContours(fill, std::vector<std::vector<cv::Point>>{contour}, 0, 255, cv::FILLED,
                   cv::LINE_8, cv::noArray(), 0, -out.box.tl() + cv::Point(1, 1));
  cv::Mat dist;
  cv::distanceTransform(fill, dist, cv::DIST_L2, 5);
  double r = 0;
  cv::Point at;
  cv::minMaxLoc(dist, nullptr, &r, nullptr, &at);
  if (r < 1) return out;
  const cv::Point2d c = cv::Point2d(at + out.box.tl() - cv::Point(1, 1));
  const double radius = p.circle_ratio * r;
  const size_t n = contour.size();
  std::vector<double> d(n);
  std::vector<bool> outside(n), border(n);
  for (size_t i = 0; i < n; ++i) {
    const cv::Point q = contour[i];
    d[i] = std::hypot(q.x - c.x, q.y - c.y);
    outside[i] = d[i] > radius;
    border[i] = q.x <= 1 || q.y <= 1 || q.x >= size.width - 2 || q.y >= size.height - 2;
  }
  // The hand's axis points from the wrist through the palm centre.
  cv::Point2d wrist(0, 0);
  int on_border = 0;
  for (size_t i = 0; i < n; ++i)
    if (border[i]) wrist += cv::Point2d(contour[i]), ++on_border;
  // Runs of outside points, cyclically, from an inside point.
  const auto first_inside = std::find(outside.begin(), outside.end(), false);
  // A run is one finger or several side by side (fingers held together leave only shallow
  // notches between their tips): its tips are the peaks of the distance from c along it, each
  // standing out from the valleys beside it by valley_depth r (hysteresis).
  struct Run {
    std::vector<cv::Point2d> tips;
    double width;
    bool touches_border;
  };
  const double drop = p.valley_depth * r;
  std::vector<Run> runs;
  if (first_inside != outside.end()) {
    const size_t start = static_cast<size_t>(first_inside - outside.begin());
    std::vector<size_t> cur;
    const auto close_run = [&]() {
      if (cur.empty()) return;
      Run run{{}, 0, false};
      size_t peak = cur.front();
      double low = d[peak];
      bool rising = true;
      for (size_t i : cur) {
        run.touches_border = run.touches_border || border[i];
        if (rising) {
          if (d[i] > d[peak]) peak = i;
          if (d[i] < d[peak] - drop) {
            if (d[peak] >= 1.05 * radius) run.tips.emplace_back(contour[peak]);
            rising = false, low = d[i];
          }
        } else {
          low = std::min(low, d[i]);
          if (d[i] > low + drop) rising = true, peak = i;
        }
      }
      if (rising && d[peak] >= 1.05 * radius) run.tips.emplace_back(contour[peak]);
      const cv::Point a = contour[cur.front()], b = contour[cur.back()];
      run.width = std::hypot(a.x - b.x, a.y - b.y);
      if (!run.tips.empty()) runs.push_back(std::move(run));
      cur.clear();
    };
    for (size_t k = 0; k < n; ++k) {
      const size_t i = (start + k) % n;
      if (outside[i])
        cur.push_back(i);
      else
        close_run();
    }
    close_run();
  }
  double widest = 0;
  std::vector<cv::Point2d> tips;
  for (const Run& run : runs) {
    if (run.touches_border) continue;
    const double fingers = static_cast<double>(run.tips.size());
    if (run.width > fingers * p.max_width * r) {
      if (!on_border && run.width > widest) widest = run.width, wrist = run.tips.front();
      continue;
    }
    if (run.width < p.min_width * r) continue;
    tips.insert(tips.end(), run.tips.begin(), run.tips.end());
  }
  const cv::Point2d wrist_at =
      on_border ? wrist / on_border : (widest > 0 ? wrist : c + cv::Point2d(0, r));
  const double axis = angle_of(c - wrist_at);
  // Tips by angle off the axis, one side to the other.
  std::vector<std::pair<double, cv::Point2d>> by_angle;
  for (const cv::Point2d& t : tips) by_angle.emplace_back(angle_diff(angle_of(t - c), axis), t);
  std::sort(by_angle.begin(), by_angle.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  out.count = std::min<int>(static_cast<int>(by_angle.size()), 5);
  by_angle.resize(static_cast<size_t>(out.count));
  if (out.count == 0) return out;
  const auto isolated = [&](size_t i) {
    for (size_t j = 0; j < by_angle.size(); ++j)
      if (j != i && std::abs(by_angle[j].first - by_angle[i].first) < p.thumb_gap_deg) return false;
    return std::abs(by_angle[i].first) >= p.thumb_angle_deg;
  };
  // The thumb sits at one end of the angular order; the others follow away from it.
  const size_t last = by_angle.size() - 1;
  bool from_front = std::abs(by_angle.front().first) >= std::abs(by_angle.back().first);
  bool thumb = false;
  if (isolated(0) && (!isolated(last) || from_front)) {
    thumb = true, from_front = true;
  } else if (isolated(last)) {
    thumb = true, from_front = false;
  }
  if (!from_front) std::reverse(by_angle.begin(), by_angle.end());
  for (size_t i = 0; i < by_angle.size(); ++i) {
    const int finger = thumb ? static_cast<int>(i) : static_cast<int>(i) + 1;
    if (finger > 4) break;
    out.extended[static_cast<size_t>(finger)] = true;
    out.tips.emplace_back(by_angle[i].second);
  }
  out.count = static_cast<int>(out.tips.size());
  return out;
}

std::optional<FingerCount> count_fingers_in_box(const cv::Mat& mask, const cv::Rect& box,
                                                const ContourFingerCountParams& p) {
  const cv::Rect b = box & cv::Rect({0, 0}, mask.size());
  if (b.empty()) return std::nullopt;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask(b).clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, b.tl());
  int best = -1;
  double best_area = p.min_area_px;
  for (size_t i = 0; i < contours.size(); ++i) {
    const double a = cv::contourArea(contours[i]);
    if (a >= best_area) best_area = a, best = static_cast<int>(i);
  }
  if (best < 0) return std::nullopt;
  return count_fingers_on_contour(contours[static_cast<size_t>(best)], mask.size(), p);
}

void ContourFingerCount::process(ProcessContext& ctx) {
  const cv::Mat& mask = require_mat(ctx, "mask", CV_8UC1);
  const HandBoxes* boxes = ctx.get<HandBoxes>("boxes");
  if (!boxes) return;
  FingerCounts out;
  for (const cv::Rect& b : boxes->boxes)
    if (auto h = count_fingers_in_box(mask, b, p_)) out.hands.push_back(std::move(*h));
  if (!out.hands.empty()) ctx.emit("counts", std::move(out));
}

HF_REGISTER_NODE(ContourFingerCount)

}  // namespace hf::nodes
