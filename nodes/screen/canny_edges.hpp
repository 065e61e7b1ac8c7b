// canny_edges: the edge map of the screen-region chain (002_..., Sec. II-C "Canny Edge
// Detection"): grey conversion (when given colour), a Gaussian blur against spurious gradients,
// then cv::Canny with a low/high hysteresis threshold (public code: blur 5, 50/150).
// Given the last frame's region (roi.region@prev, as hough_lines gets it) only hough_lines'
// search box (the region's box grown by search_margin_frac, the same value as hough_lines') is
// computed, from that box grown by the blur's and the Sobel's reach so that its pixels see the
// same neighbourhood as in the whole image; the rest of the map is 0. (Hysteresis can still
// differ at the box's edge: a weak edge connected to a strong one only outside the box.)
// Without a region, the whole image.
//
// Inputs: image (Mat 8UC3 BGR or 8UC1), region (optional ScreenQuad)
// Outputs: edges (Mat 8UC1, 255 = edge)
// Parameters: blur_ksize (odd, 0/1 = none), low, high, aperture (Sobel size 3/5/7), l2_gradient,
//   search_margin_frac
//
//   - id: edges
//     type: canny_edges
//     inputs: { image: camera.frame }
//     params: { blur_ksize: 5, low: 50, high: 150 }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct CannyEdgesParams {
  int blur_ksize = 5;
  double low = 50, high = 150;
  int aperture = 3;
  bool l2_gradient = false;
  double search_margin_frac = 0.25;
};

class CannyEdges final : public Node {
 public:
  using Params = CannyEdgesParams;
  static NodeSpec spec();
  explicit CannyEdges(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
