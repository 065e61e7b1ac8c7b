// ar_render: the augmented view (Ng, Tan, Wong, 000_..., Sec. IV, Fig. 6): the virtual cube and
// the hand axes (x red, y green, z blue) drawn into the rectified left image at the hand pose, and
// optionally the features of Sec. III-C (tips yellow, thumb/middle circled, defects cyan, palm
// centre magenta). Frames without a hand pass through unchanged.
//
// Inputs: image (Mat 8UC3, rectified left), pose (HandFramePose, optional),
//   features (HandFeatures2D, optional)
// Outputs: image (Mat 8UC3)
// Parameters: thickness
//
//   - id: render
//     type: ar_render
//     inputs: { image: rect_left.image, pose: pose.pose, features: features_left.features }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct ArRenderParams {
  int thickness = 2;
};

class ArRender final : public Node {
 public:
  using Params = ArRenderParams;
  static NodeSpec spec();
  explicit ArRender(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
