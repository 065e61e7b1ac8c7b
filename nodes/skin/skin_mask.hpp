// skin_mask: skin-colour segmentation in YCbCr (Ng, Tan, Wong, 000_..., Sec. III-B, eq. (1)):
// a pixel is skin when cb_min <= Cb <= cb_max and cr_min <= Cr <= cr_max (77..127, 133..173),
// followed by the morphological clean-up of Sec. III-B: an opening removes small noise regions and
// a closing connects adjacent large regions (elliptic kernels; size 0 = skip).
// route: fused (default) computes Cb/Cr and the threshold in one pass over the pixels in OpenCV's
// fixed point (bit-identical to cvtColor + inRange) and the opening/closing on a bit-packed mask
// (64 pixels per word; bit-identical to morphologyEx); route: opencv is the plain OpenCV calls.
// An 8UC1 input is a mask thresholded already and gets the clean-up only: with it a graph can
// threshold a view before rectifying it (skin_mask with open_px: 0, close_px: 0 on the raw view,
// stereo_rectify interpolation: nearest on that mask, then this), which keeps the clean-up in
// rectified geometry but rectifies one byte per pixel instead of three (no colour remap; but see
// stereo_rectify.hpp for what that costs in skin on noisy views).
//
// track (optional, HandContour: hand_contour.contour@prev): only the window around the hand found
// in the previous frame (its bounding box + track_margin_px, see track_window()) is segmented,
// the rest of the mask is 0; no hand there = the whole image. The window is segmented as an image
// of its own (its edges are image borders to the clean-up), so the mask equals the full one except
// within a kernel of the window's edges, which the margin keeps away from the hand. The windowed
// masks come from WindowBuffers (stereo_types.hpp): a released mask is reused, only what the last
// window leaves is cleared, and the clean-up writes straight into the window.
//
// adapt (off by default; needs track and an 8UC3 image): eq. (1)'s fixed box misses skin whose
// chroma the lighting moved out of it (highlights below cb_min, a darker or redder skin tone),
// and widening the box takes in the wooden desk. With adapt the previous frame's hand says what
// this hand looks like: CrCb histograms (bins adapt_bin wide) of the hand (its filled contour,
// eroded by adapt_inner_px for the motion since) and of the rest of the window (outside the
// contour grown by adapt_outer_px); a pixel eq. (1) rejects is skin when it lies in the loose box
// adapt_cb_min..adapt_cb_max, adapt_cr_min..cr_max and the hand's normalised count of its bin is
// at least adapt_ratio of the two counts' sum (a Bayes decision with equal priors). The clean-up
// follows, as without it. The window's Cr and Cb come from the threshold's own pass
// (skin_threshold_chroma), bit-identical to cvtColor's, and the mask equals the one computed from
// cvtColor, fillPoly, erode and dilate.
//
// Inputs: image (Mat 8UC3 BGR, or 8UC1 mask), track (HandContour, optional)
// Outputs: mask (Mat 8UC1, 255 = skin)
// Parameters: cb_min, cb_max, cr_min, cr_max, open_px, close_px, route, track_margin_px, adapt,
//   adapt_inner_px, adapt_outer_px, adapt_bin, adapt_cb_min, adapt_cb_max, adapt_cr_min,
//   adapt_ratio
//
//   - id: skin_left
//     type: skin_mask
//     inputs: { image: rect_left.image }
//     params: { cb_min: 77, cb_max: 127, cr_min: 133, cr_max: 173 }
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

struct SkinMaskParams {
  int cb_min = 77, cb_max = 127, cr_min = 133, cr_max = 173;
  // adapt (see the comment above): the chroma model learnt from the previous hand.
  bool adapt = false;
  int adapt_inner_px = 4, adapt_outer_px = 6, adapt_bin = 4;
  int adapt_cb_min = 77, adapt_cr_min = 125, adapt_cb_max = 135;
  double adapt_ratio = 0.5;
  int open_px = 3, close_px = 7;
  std::string route = "fused";
  int track_margin_px = 32;
};

// Eq. (1) and the clean-up, outside the node for reuse by tests and other graphs.
cv::Mat skin_mask_ycbcr(const cv::Mat& bgr, const SkinMaskParams& p);
// Eq. (1) alone in one pass (the `fused` route's threshold; 8UC3 in, 8UC1 0/255 out). wide: with
// AVX2 when the CPU has it (16 pixels per step in 256 bits; false = the 128-bit code); the same
// mask either way.
cv::Mat skin_threshold_fused(const cv::Mat& bgr, const SkinMaskParams& p, bool wide = true);
// The clean-up alone (opening, then closing, by `route`) of an 8UC1 mask (non-zero = skin).
cv::Mat skin_clean_up(const cv::Mat& mask, const SkinMaskParams& p);
// The same into `out` (allocated unless it has the mask's size: a window written in place).
void skin_clean_up(const cv::Mat& mask, const SkinMaskParams& p, cv::Mat& out);
// skin_threshold_fused, and from the same pass the image's chroma: `chroma` (16UC1, allocated
// here) holds Cr << 8 | Cb per pixel, cv::COLOR_BGR2YCrCb's Cr and Cb exactly (adapt's input).
cv::Mat skin_threshold_chroma(const cv::Mat& bgr, const SkinMaskParams& p, cv::Mat& chroma,
                              bool wide = true);
// adapt itself: skin_adapt.hpp; the bit-packed clean-up (binary_open_close): bit_image.hpp.

class SkinMask final : public Node {
 public:
  using Params = SkinMaskParams;
  static NodeSpec spec();
  explicit SkinMask(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  WindowBuffers buffers_;  // the output masks with a track window
};

}  // namespace hf::nodes
