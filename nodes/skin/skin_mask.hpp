// skin_mask: skin-colour segmentation in YCbCr (Ng, Tan, Wong, 000_..., Sec. III-B, eq. (1)):
// a pixel is skin when cb_min <= Cb <= cb_max and cr_min <= Cr <= cr_max (77..127, 133..173),
// followed by the morphological clean-up of Sec. III-B: an opening removes small noise regions and
// a closing connects adjacent large regions (elliptic kernels; size 0 = skip).
//
// Inputs: image (Mat 8UC3 BGR)   Outputs: mask (Mat 8UC1, 255 = skin)
// Parameters: cb_min, cb_max, cr_min, cr_max, open_px, close_px
//
//   - id: skin_left
//     type: skin_mask
//     inputs: { image: rect_left.image }
//     params: { cb_min: 77, cb_max: 127, cr_min: 133, cr_max: 173 }
#pragma once

#include <opencv2/core.hpp>

#include "core/node.hpp"

namespace hf::nodes {

struct SkinMaskParams {
  int cb_min = 77, cb_max = 127, cr_min = 133, cr_max = 173;
  int open_px = 3, close_px = 7;
};

// Eq. (1) and the clean-up, outside the node for reuse by tests and other graphs.
cv::Mat skin_mask_ycbcr(const cv::Mat& bgr, const SkinMaskParams& p);

class SkinMask final : public Node {
 public:
  using Params = SkinMaskParams;
  static NodeSpec spec();
  explicit SkinMask(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
