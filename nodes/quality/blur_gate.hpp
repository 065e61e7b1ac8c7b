// blur_gate: rejects blurred frames by the variance of the Laplacian (002_..., Sec. II-A
// "Laplacian Variance for Blur Detection": a sharp image has strong second-derivative responses at
// its edges, a blurred one weak ones). Public code: variance below 120 = blurred. The score is
// computed on the grey image with cv::Laplacian (ksize 1, 64-bit float).
//
// Inputs: image (Mat 8UC3/8UC1)
// Outputs: image (the same Mat, only when accepted), quality (FrameQuality, every frame)
// Parameters: min_variance
//
//   - id: blur
//     type: blur_gate
//     inputs: { image: camera.frame }
//     params: { min_variance: 120 }
#pragma once

#include <opencv2/core.hpp>

#include "core/node.hpp"

namespace hf::nodes {

struct BlurGateParams {
  double min_variance = 120;
};

// The variance of the Laplacian of the grey image.
double laplacian_variance(const cv::Mat& image);

class BlurGate final : public Node {
 public:
  using Params = BlurGateParams;
  static NodeSpec spec();
  explicit BlurGate(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
