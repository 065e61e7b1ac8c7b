// harris_refine: moves each screen corner to the strongest Harris response within +-window_px
// (002_..., Sec. II-D "Harris-Based Corner Refinement": R = det(M) - k trace(M)^2 in a small ROI
// around each pre-estimated corner, so a corner cannot drift into the screen's contents).
// Public code: +-4 px, blockSize 2, ksize 3, k 0.04. The maximum is refined to sub-pixel by a
// parabola through its neighbours; a window without a positive response keeps the corner.
//
// Inputs: image (Mat 8UC3/8UC1), quad (ScreenQuad)   Outputs: quad (ScreenQuad, refined)
// Parameters: window_px, block_size, ksize, k
//
//   - id: refined
//     type: harris_refine
//     inputs: { image: camera.frame, quad: corners.quad }
//     params: { window_px: 4 }
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "core/node.hpp"

namespace hf::nodes {

struct HarrisRefineParams {
  int window_px = 4;
  int block_size = 2, ksize = 3;
  double k = 0.04;
};

// The refined position of `corner` in `grey` (8UC1); exposed for tests.
cv::Point2f harris_refine_point(const cv::Mat& grey, cv::Point2f corner,
                                const HarrisRefineParams& p);

class HarrisRefine final : public Node {
 public:
  using Params = HarrisRefineParams;
  static NodeSpec spec();
  explicit HarrisRefine(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
