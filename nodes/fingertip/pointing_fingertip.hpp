// pointing_fingertip: the index fingertip of a pointing hand from its contour (002_..., Sec.
// II-F; the classical replacement of the paper's MediaPipe landmark 8): the convex hull of the
// hand contour, and among its vertices the one farthest from where the hand enters the view.
// The entry ("base") is the mean of the contour points lying on the boundary of the searched
// area (the image border, and the region's border when a region is given: a finger inside the
// screen is cut there by region_mask); a hand wholly inside has its palm centre (the maximum of
// the distance transform) as base. Hull vertices on that boundary are never the tip. With a
// region the tip must lie inside it (else: no fingertip). With cap_arc_px > 0 the point reported
// is not the extreme vertex but the midpoint of the two contour points cap_arc_px of arc length
// on either side of it: for a finger of half-width a with a round end and cap_arc_px ~ pi a / 2,
// the centre of the fingertip's pad, where hand datasets (TI1K) put the fingertip label; it also
// recentres a vertex that lies on one side of the cap. 0 (default) keeps the vertex, the extreme
// point (the synthetic ground truth's convention). The output type is what a landmark
// node produces too (hf::Fingertip, finger 1 = index).
//
// Inputs: contour (HandContour), region (optional ScreenQuad)   Outputs: tip (Fingertip)
// Parameters: border_px, min_length_px, cap_arc_px
//
//   - id: tip_raw
//     type: pointing_fingertip
//     inputs: { contour: hand.contour, region: roi.region }
//     params: { border_px: 4 }
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/node.hpp"

namespace hf::nodes {

struct PointingFingertipParams {
  double border_px = 4;
  double min_length_px = 15;
  double cap_arc_px = 0;
};

// The midpoint of the contour points arc_px (arc length) before and after contour[vertex].
cv::Point2f cap_centre(const std::vector<cv::Point>& contour, int vertex, double arc_px);

class PointingFingertip final : public Node {
 public:
  using Params = PointingFingertipParams;
  static NodeSpec spec();
  explicit PointingFingertip(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
