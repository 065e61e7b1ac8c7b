// region_mask: keeps only the part of a mask inside the screen region (002_..., Sec. II-F:
// "Detection is constrained to a predefined region of interest to reduce false positives"). In a
// first-person view of a desk the wood, the arm and a mug are skin-coloured too; inside the lit
// display only the pointing finger is. The polygon is shrunk by inset_px so the bezel's edge
// pixels do not join the finger. With the region unconnected the whole mask passes; with it
// connected but empty (no screen) the output is all zero when require_region is set.
//
// Inputs: mask (Mat 8UC1), region (optional ScreenQuad)   Outputs: mask (Mat 8UC1)
// Parameters: inset_px, require_region
//
//   - id: inroi
//     type: region_mask
//     inputs: { mask: skin.mask, region: roi.region }
//     params: { inset_px: 2, require_region: true }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct RegionMaskParams {
  int inset_px = 2;
  bool require_region = true;
};

class RegionMask final : public Node {
 public:
  using Params = RegionMaskParams;
  static NodeSpec spec();
  explicit RegionMask(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
