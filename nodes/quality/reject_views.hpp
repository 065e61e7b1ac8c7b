// reject_views: marks calibration views that a quality gate rejected (002_..., Sec. II-A/B: "these
// images undergo automated data cleaning to remove frames affected by excessive blur or noise"),
// so the calibration sink lists them with the gate's reason instead of using them. The first
// rejecting gate's reason wins; a view already unusable keeps its own reason.
//
// Inputs: corners (ChessboardCorners), blur (optional FrameQuality), noise (optional FrameQuality)
// Outputs: corners (ChessboardCorners)
//
//   - id: cleaned
//     type: reject_views
//     inputs: { corners: corners.corners, blur: blur.quality, noise: noise.quality }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

class RejectViews final : public Node {
 public:
  using Params = NoParams;
  static NodeSpec spec();
  void process(ProcessContext& ctx) override;
};

}  // namespace hf::nodes
