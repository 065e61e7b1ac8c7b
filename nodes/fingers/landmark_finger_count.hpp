// landmark_finger_count: extended fingers from MediaPipe's 21 hand landmarks, by joint angles
// (not by distances from the wrist, which call a bent thumb extended: a thumb tip is often
// farther from the wrist than its IP joint however it is bent). Flexion at a joint = the angle
// between the bone before it and the bone after it (0 = straight), in 3D (z as the model gives
// it, scaled like x; use_depth: false = in the image plane).
//   index..little: extended when the flexion at PIP plus DIP is below finger_flex_deg and the
//     flexion at MCP (wrist->MCP against MCP->PIP) below finger_mcp_deg;
//   thumb (its own chain CMC 1, MCP 2, IP 3, tip 4): extended when the flexion at MCP plus IP is
//     below thumb_flex_deg and it stands away from the palm: the angle between MCP->tip and the
//     index metacarpal (wrist 0 -> index MCP 5) is at least thumb_spread_deg (a straight thumb
//     laid along the index, as when showing four, is not held out).
// Hands come as a HandLandmarksList (mp_hand_landmarks' `hands`) or one HandLandmarks; none =
// an empty packet (no hand), never a count of 0.
//
// Inputs: hands (HandLandmarksList, optional), landmarks (HandLandmarks, optional)
// Outputs: counts (FingerCounts)
// Parameters: finger_flex_deg, finger_mcp_deg, thumb_flex_deg, thumb_spread_deg, use_depth
//
//   - id: count
//     type: landmark_finger_count
//     inputs: { hands: hand.hands }
//     params: { finger_flex_deg: 70, thumb_flex_deg: 25, thumb_spread_deg: 10 }
#pragma once

#include <array>

#include "core/node.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

struct LandmarkFingerCountParams {
  // Chosen on the tuning data set only (epsrc; README "Finger counting"): a grid of finger_flex
  // 40-120, finger_mcp 50-90, thumb_flex 20-100, thumb_spread 0-50; exact counts are flat over
  // finger_flex 60-80 and finger_mcp 50-90, and the thumb's flexion decides (25-30).
  double finger_flex_deg = 70, finger_mcp_deg = 70;
  double thumb_flex_deg = 25, thumb_spread_deg = 10;
  bool use_depth = true;
};

// The joint flexions of one hand in degrees: [finger][joint], joint 0 MCP, 1 PIP (IP for the
// thumb), 2 DIP (unused for the thumb); and the thumb's spread from the index metacarpal.
struct HandAngles {
  std::array<std::array<double, 3>, 5> flex{};
  double thumb_spread = 0;
};
HandAngles hand_angles(const HandLandmarks& h, bool use_depth);

FingerCount count_fingers_from_landmarks(const HandLandmarks& h,
                                         const LandmarkFingerCountParams& p);

class LandmarkFingerCount final : public Node {
 public:
  using Params = LandmarkFingerCountParams;
  static NodeSpec spec();
  explicit LandmarkFingerCount(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
