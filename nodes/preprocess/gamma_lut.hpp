// gamma_lut: gamma correction by a 256-entry lookup table (002_..., Sec. II-A "Pre-Processing":
// I_gamma = 255 (I / 255)^(1 / gamma), compensating the camera's non-linear response and lifting
// mid-tones). Public code: gamma 1.25. Works on any 8-bit image, per channel.
// Automatic exposure (`target_mean` > 0, not in the paper): each frame gets its own gamma, the one
// that maps the frame's mean intensity m (0..1, every 4th pixel of every 4th row) to target_mean,
// gamma = ln(m) / ln(target_mean), limited to [1 / max_gamma, max_gamma]: a dark backlit frame is
// lifted, a well-exposed one is left nearly as it is.
//
// Inputs: image (Mat 8U, 1 or 3 channels)   Outputs: image (Mat, same type)
// Parameters: gamma, target_mean, max_gamma
//
//   - id: gamma
//     type: gamma_lut
//     inputs: { image: camera.frame }
//     params: { gamma: 1.25 }
#pragma once

#include <opencv2/core.hpp>

#include "core/node.hpp"

namespace hf::nodes {

struct GammaLutParams {
  double gamma = 1.25;
  double target_mean = 0;  // > 0: per-frame gamma mapping the mean intensity to this
  double max_gamma = 3;
};

// The 256-entry table I' = 255 (I / 255)^(1 / gamma).
cv::Mat gamma_table(double gamma);
// The gamma mapping the mean intensity (0..1) of an 8-bit image to target (0..1), limited to
// [1 / max_gamma, max_gamma]; 1 for an empty, black or white image.
double auto_gamma(const cv::Mat& img, double target, double max_gamma);

class GammaLut final : public Node {
 public:
  using Params = GammaLutParams;
  static NodeSpec spec();
  explicit GammaLut(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  cv::Mat lut_;
};

}  // namespace hf::nodes
