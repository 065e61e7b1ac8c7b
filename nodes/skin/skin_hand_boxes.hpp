// skin_hand_boxes: hand boxes from a coarse skin mask, for box_skin_mask to refine: the
// connected components of the mask, largest first, that cover at least min_area_frac of the image,
// up to max_hands, each bounding box grown by grow_frac of its longer side (so the hand's edges,
// which a coarse mask misses, are inside) and clipped to the image. No component large enough = an
// empty packet ("no hand"), never an invented box.
//
// Inputs: mask (Mat 8UC1)   Outputs: boxes (HandBoxes)
// Parameters: min_area_frac, max_hands, grow_frac
//
//   - id: boxes
//     type: skin_hand_boxes
//     inputs: { mask: coarse.mask }
//     params: { min_area_frac: 0.01, max_hands: 2, grow_frac: 0.1 }
#pragma once

#include <opencv2/core.hpp>

#include "core/node.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

struct SkinHandBoxesParams {
  double min_area_frac = 0.01;
  int max_hands = 2;
  double grow_frac = 0.1;
};

// The node's boxes of `mask` (non-zero = skin).
HandBoxes skin_hand_boxes(const cv::Mat& mask, const SkinHandBoxesParams& p);

class SkinHandBoxes final : public Node {
 public:
  using Params = SkinHandBoxesParams;
  static NodeSpec spec();
  explicit SkinHandBoxes(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
