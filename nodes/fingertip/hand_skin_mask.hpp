// hand_skin_mask: a skin mask for real, outdoor first-person views (002_..., Sec. II-F: "skin
// mask -> hand contour"), eq. (1)'s YCbCr box made adaptive to the image, for the hand images
// where the fixed box fails (TI1K: brown soil and wood share the hand's chroma; the sunlit
// fingertip is clipped white and has no chroma at all).
//   1. candidates: Cb in [cb_min, cb_max] and Cr in [cr_min, cr_max] (eq. (1): 77..127, 133..173);
//   2. luma_split: otsu — the candidates' luminance is split by Otsu's threshold and only the
//      brighter class is kept: a hand near the camera is lit, the soil or wood of the same chroma
//      behind it is darker (none: no split). Per image, no fixed brightness;
//   3. clipped highlights: pixels whose luminance is at least clip_luma with a neutral chroma
//      (|Cr - 128|, |Cb - 128| <= clip_chroma) are what the sensor saturated; a connected set of
//      them touching the skin of step 2 and smaller than max_highlight_frac of the image is
//      taken as skin (the glare on a finger), one not touching it (sky, a white wall) is not;
//   4. an opening (open_px, removes thin background streaks of skin colour) and a closing
//      (close_px), elliptic kernels, 0 = skip.
// Inputs: image (Mat 8UC3 BGR)   Outputs: mask (Mat 8UC1, 255 = skin)
// Parameters: cb_min, cb_max, cr_min, cr_max, luma_split, clip_luma, clip_chroma,
//   max_highlight_frac, open_px, close_px
//
//   - id: skin
//     type: hand_skin_mask
//     inputs: { image: camera.image }
//     params: { luma_split: otsu, clip_luma: 250, open_px: 7 }
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct HandSkinMaskParams {
  int cb_min = 77, cb_max = 127, cr_min = 133, cr_max = 173;
  std::string luma_split = "otsu";
  int clip_luma = 250;
  int clip_chroma = 4;
  double max_highlight_frac = 0.02;
  int open_px = 7, close_px = 7;
};

// Otsu's threshold of the grey levels where mask != 0: the t for which {<= t} and {> t} have the
// largest between-class variance; -1 when fewer than two pixels or a single level are masked.
int otsu_threshold(const cv::Mat& grey, const cv::Mat& mask);

// The four steps above, outside the node for tests.
cv::Mat hand_skin_mask(const cv::Mat& bgr, const HandSkinMaskParams& p);

class HandSkinMask final : public Node {
 public:
  using Params = HandSkinMaskParams;
  static NodeSpec spec();
  explicit HandSkinMask(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
