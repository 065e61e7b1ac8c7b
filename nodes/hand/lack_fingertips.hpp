// lack_fingertips: fingertips from the convex hull (Lack 2014, Sec. 3.4.1, Fig. 3.10). The hull of
// the hand contour touches each finger at several points (with convexity defects between
// fingers); a hull point is discarded when it is closer to the palm centre than
// `min_tip_factor` x palm radius (thesis: the radius itself), and consecutive hull points less than
// 20 px apart are merged into the one furthest from the palm unless they are at least 10 degrees
// apart around the palm centre (the thesis' angle rule keeping close neighbouring fingers).
// Points where the segmentation disc cut the hand (the forearm) are no tips. Each tip's depth is
// looked up in the depth map; when it is not on the hand (dilated edge, no reading), the nearest
// hand pixel within `search_px` whose depth is within `depth_band_mm` of the palm's is used (the
// thesis' region query); a tip with none is dropped (it lies on the background the segmentation
// band took in).
//
// Inputs: segment (HandSegment), palm (PalmCircle), depth (Mat 16UC1 mm, optional)
// Outputs: tips (FingertipSet, in hull order; empty when the hand has no contour)
// Parameters: min_tip_factor, merge_px (20), merge_deg (10), search_px, depth_band_mm,
//   cut_margin_px, max_tips
//
//   - id: tips
//     type: lack_fingertips
//     inputs: { segment: morph.segment, palm: palm.palm, depth: camera.depth }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct FingertipsParams {
  double min_tip_factor = 1.6;
  double merge_px = 20;
  double merge_deg = 10;
  int search_px = 6;
  double depth_band_mm = 100;
  int max_tips = 5;
  double cut_margin_px = 8;
};

class Fingertips final : public Node {
 public:
  using Params = FingertipsParams;
  static NodeSpec spec();
  explicit Fingertips(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// The 2D part (for tests): tips of `seg` around `palm`, in hull order.
std::vector<cv::Point2f> find_fingertips(const HandSegment& seg, const PalmCircle& palm,
                                         const FingertipsParams& p);

}  // namespace hf::lack
