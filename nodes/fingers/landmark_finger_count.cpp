#include "nodes/fingers/landmark_finger_count.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec LandmarkFingerCount::spec() {
  return SpecBuilder<LandmarkFingerCount>("landmark_finger_count", "fingers")
      .summary(
          "Extended fingers from 21 hand landmarks by joint flexion; the thumb by its own "
          "flexion and its spread from the index metacarpal.")
      .reference("MediaPipe Hands landmark topology; issue 23")
      .optional_input<HandLandmarksList>("hands", "every hand of the frame (mp_hand_landmarks)")
      .optional_input<HandLandmarks>("landmarks", "one hand (used when `hands` is empty)")
      .output<FingerCounts>("counts", "per hand: count, which fingers, tips; empty = no hand")
      .param(&Params::finger_flex_deg, "finger_flex_deg",
             "index..little: extended below this PIP + DIP flexion (deg)", 0, 360)
      .param(&Params::finger_mcp_deg, "finger_mcp_deg",
             "index..little: and below this MCP flexion (deg)", 0, 180)
      .param(&Params::thumb_flex_deg, "thumb_flex_deg",
             "thumb: extended below this MCP + IP flexion (deg)", 0, 360)
      .param(&Params::thumb_spread_deg, "thumb_spread_deg",
             "thumb: and at least this far from the index metacarpal (deg)", 0, 180)
      .param(&Params::use_depth, "use_depth", "angles in 3D with the model's z (false = 2D)")
      .parallel()
      .example(
          "- id: count\n  type: landmark_finger_count\n  inputs: { hands: hand.hands }\n"
          "  params: { finger_flex_deg: 70, thumb_flex_deg: 25, thumb_spread_deg: 10 }")
      .build();
}

namespace {

cv::Vec3d at(const HandLandmarks& h, int i, bool depth) {
  const cv::Point3f& p = h.points[static_cast<size_t>(i)];
  return {p.x, p.y, depth ? p.z : 0.0};
}

// The angle between two vectors in degrees (0 when either is zero).
double angle_between(const cv::Vec3d& a, const cv::Vec3d& b) {
  const double na = cv::norm(a), nb = cv::norm(b);
  if (na == 0 || nb == 0) return 0;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) * 180 / std::numbers::pi;
}

}  // namespace

HandAngles hand_angles(const HandLandmarks& h, bool use_depth) {
  HandAngles a;
  const auto bone = [&](int from, int to) { return at(h, to, use_depth) - at(h, from, use_depth); };
  // Thumb: CMC 1, MCP 2, IP 3, tip 4; flexion at MCP (1->2 against 2->3) and IP.
  a.flex[0] = {angle_between(bone(1, 2), bone(2, 3)), angle_between(bone(2, 3), bone(3, 4)), 0};
  for (int f = 1; f < 5; ++f) {
    const int m = 4 * f + 1;  // MCP; PIP m+1, DIP m+2, tip m+3
    a.flex[static_cast<size_t>(f)] = {angle_between(bone(0, m), bone(m, m + 1)),
                                      angle_between(bone(m, m + 1), bone(m + 1, m + 2)),
                                      angle_between(bone(m + 1, m + 2), bone(m + 2, m + 3))};
  }
  a.thumb_spread = angle_between(bone(2, 4), bone(0, 5));
  return a;
}

FingerCount count_fingers_from_landmarks(const HandLandmarks& h,
                                         const LandmarkFingerCountParams& p) {
  const HandAngles a = hand_angles(h, p.use_depth);
  FingerCount out;
  out.extended[0] =
      a.flex[0][0] + a.flex[0][1] < p.thumb_flex_deg && a.thumb_spread >= p.thumb_spread_deg;
  for (size_t f = 1; f < 5; ++f)
    out.extended[f] =
        a.flex[f][1] + a.flex[f][2] < p.finger_flex_deg && a.flex[f][0] < p.finger_mcp_deg;
  std::vector<cv::Point2f> pts;
  for (const cv::Point3f& q : h.points) pts.emplace_back(q.x, q.y);
  out.box = cv::boundingRect(pts);
  for (size_t f = 0; f < 5; ++f)
    if (out.extended[f]) {
      ++out.count;
      out.tips.push_back(pts[4 * f + 4]);
    }
  return out;
}

void LandmarkFingerCount::process(ProcessContext& ctx) {
  FingerCounts out;
  if (const auto* list = ctx.get<HandLandmarksList>("hands"); list && !list->hands.empty()) {
    for (const HandLandmarks& h : list->hands)
      out.hands.push_back(count_fingers_from_landmarks(h, p_));
  } else if (const auto* one = ctx.get<HandLandmarks>("landmarks")) {
    out.hands.push_back(count_fingers_from_landmarks(*one, p_));
  }
  if (!out.hands.empty()) ctx.emit("counts", std::move(out));
}

HF_REGISTER_NODE(LandmarkFingerCount)

}  // namespace hf::nodes
