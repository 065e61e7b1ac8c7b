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
// band took in). A tip also needs an edge of the object under it: where readings just outside the
// mask leave the segment's depth band but continue the surface inside (within `continuity_mm` of
// a neighbour inside), the mask ends because the band cut the forearm, not because a finger does
// (a real tip ends at a jump to the background or at missing readings); a hull point with three
// such pixels within `cut_margin_px` is no tip, as at the segmentation disc's cut.
//
// Inputs: segment (HandSegment), palm (PalmCircle), depth (Mat 16UC1 mm, optional)
// Outputs: tips (FingertipSet, in hull order; empty when the hand has no contour)
// Parameters: min_tip_factor, merge_px (20), merge_deg (10), search_px, depth_band_mm,
//   cut_margin_px, continuity_mm, max_tips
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
  double continuity_mm = 20;
  double split_dip_factor = 0.5;
  double max_width_factor = 0.8;
  double width_probe_factor = 0.5;
};

// The deepest point of the contour arc from index `from` to `to` (stepping by `dir`) below the
// chord between them (px).
double contour_dip(const std::vector<cv::Point>& contour, int from, int to, int dir);

// The mask's width across the line from `tip` to the palm centre, `probe_factor` palm radii
// behind the tip (px; 0 when that point is off the mask, or on the palm disc: behind a tip that
// close to the palm, a bent thumb's, the mask is the palm's width, not the finger's).
double width_behind(const cv::Mat& mask, cv::Point2f tip, const PalmCircle& palm,
                    double probe_factor);

// How many pixels within `radius` of `at` lie outside `mask` with a reading outside the band (at
// least `band_mm` from `band_from_mm`) within `continuity_mm` of a neighbour inside the mask: where
// the mask ends only because the band does while the surface goes on (the band's cut through the
// forearm); a real edge has a jump or no readings.
int band_cut_pixels(const cv::Mat& mask, const cv::Mat& depth, cv::Point at, int radius,
                    float band_from_mm, float band_mm, double continuity_mm);

class Fingertips final : public Node {
 public:
  using Params = FingertipsParams;
  static NodeSpec spec();
  explicit Fingertips(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// The 2D part (for tests): tips of `seg` around `palm`, in hull order; with `depth`, hull points
// at a depth-band cut (band_cut_pixels) are no candidates.
std::vector<cv::Point2f> find_fingertips(const HandSegment& seg, const PalmCircle& palm,
                                         const FingertipsParams& p, const cv::Mat* depth = nullptr);

}  // namespace hf::lack
