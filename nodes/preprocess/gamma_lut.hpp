// gamma_lut: gamma correction by a 256-entry lookup table (002_..., Sec. II-A "Pre-Processing":
// I_gamma = 255 (I / 255)^(1 / gamma), compensating the camera's non-linear response and lifting
// mid-tones). Public code: gamma 1.25. Works on any 8-bit image, per channel.
//
// Inputs: image (Mat 8U, 1 or 3 channels)   Outputs: image (Mat, same type)
// Parameters: gamma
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
};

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
