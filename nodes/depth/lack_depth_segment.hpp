// lack_depth_segment: background segmentation on depth (Lack 2014, Sec. 3.2). A pixel H is a hand
// pixel when |H(z) - Cp(z)| < 10 cm and |H(x,y) - Cp(x,y)| < 55 px around the seed Cp (the
// previous frame's palm centre, or the locator's point) and Cp(z) the median depth of this frame
// around it (within the band of the seed's depth). Holes from missing or shadowed depth are
// repaired as in the thesis: the region connected to the seed is flood-filled and its outer
// contours are filled. When the seed is not on the hand (the "negative flood-fill mask" of
// Sec. 3.6.3) the nearest hand pixel is used instead; with none, nothing is emitted.
//
// The thesis' 55 px assumed its hand of 80 px at 80 cm; a hand reaching 100 mm from the palm
// centre at 750 mm spans 70 px with f = 525, so graphs set radius_px to fit their camera.
//
// Inputs: depth (Mat 16UC1, mm), seed (HandSeed)
// Outputs: segment (HandSegment: full-size 8UC1 mask, its roi = the disc's box, and the disc it
//   was cut from; the masks come from a pool reused once no packet holds them)
// Parameters: radius_px (55), depth_band_mm (100), fill_holes (true)
//
//   - id: segment
//     type: lack_depth_segment
//     inputs: { depth: camera.depth, seed: locate.seed }
//     params: { radius_px: 55, depth_band_mm: 100 }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct DepthSegmentParams {
  double radius_px = 55;
  double depth_band_mm = 100;
  bool fill_holes = true;
};

class DepthSegment final : public Node {
 public:
  using Params = DepthSegmentParams;
  static NodeSpec spec();
  explicit DepthSegment(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  MaskPool pool_;
};

}  // namespace hf::lack
