// lack_palm_center: the palm centre and radius (Lack 2014, Sec. 3.3, Figs. 3.8-3.9): the distance
// transform of the hand mask, smoothed with a 25x25 Gaussian; of the local maxima within
// `candidate_ratio` of the highest (competing candidates, Fig. 3.9) the one nearest the wrist
// (furthest along `wrist_dir_deg`, 90 = image down) is chosen. The smoothing pulls that peak
// towards the forearm (a long wide ridge), which feeds back through the next frame's seed, so the
// centre is the raw distance maximum within `refine_px` of it. The radius is the distance to
// the nearest background pixel, scaled by `radius_scale` ("slightly larger", Sec. 3.1.1). The palm
// depth is the median depth within half the radius (Sec. 3.5.1: all joints at the palm's depth).
// Undefined status (Sec. 3.6.3): a mask that fills its whole disc (the negative flood-fill mask)
// or a centre outside the image emits nothing, so the locator searches again next frame.
//
// Inputs: segment (HandSegment); depth (Mat 16UC1 mm, optional: without it the segment's depth)
// Outputs: palm (PalmCircle)
// Parameters: blur_px (25), candidate_ratio, wrist_dir_deg, refine_px, radius_scale, min_radius_px,
//   max_fill (fraction of the segmentation disc above which the mask is negative)
//
//   - id: palm
//     type: lack_palm_center
//     inputs: { segment: morph.segment, depth: camera.depth }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct PalmCenterParams {
  int blur_px = 25;
  double candidate_ratio = 0.9;
  double wrist_dir_deg = 90;
  int refine_px = 12;
  double radius_scale = 1.1;
  double min_radius_px = 4;
  double max_fill = 0.9;
};

class PalmCenter final : public Node {
 public:
  using Params = PalmCenterParams;
  static NodeSpec spec();
  explicit PalmCenter(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::lack
