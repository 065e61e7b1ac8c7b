// finger_count_overlay: the counted hands drawn on the image, to check a count by eye: each hand's
// box (green), a dot on each extended finger's tip, the count and the fingers' initials (T I M R
// L) above the box; a frame without a counted hand says "no hand" (not 0).
//
// Inputs: image (Mat 8UC3), counts (FingerCounts, optional)   Outputs: image (Mat 8UC3)
//
//   - id: overlay
//     type: finger_count_overlay
//     inputs: { image: camera.image, counts: count.counts }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct FingerCountOverlayParams {};

class FingerCountOverlay final : public Node {
 public:
  using Params = FingerCountOverlayParams;
  static NodeSpec spec();
  explicit FingerCountOverlay(const Params&) {}
  void process(ProcessContext& ctx) override;
};

}  // namespace hf::nodes
