// canny_edges: the edge map of the screen-region chain (002_..., Sec. II-C "Canny Edge
// Detection"): grey conversion (when given colour), a Gaussian blur against spurious gradients,
// then cv::Canny with a low/high hysteresis threshold (public code: blur 5, 50/150).
//
// Inputs: image (Mat 8UC3 BGR or 8UC1)   Outputs: edges (Mat 8UC1, 255 = edge)
// Parameters: blur_ksize (odd, 0/1 = none), low, high, aperture (Sobel size 3/5/7), l2_gradient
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
