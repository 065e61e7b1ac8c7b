// denoise: edge-preserving noise reduction (002_..., Sec. II-A "Denoising ... while preserving
// edges"). method nlm is the public code's non-local means (cv::fastNlMeansDenoisingColored,
// h = 8, template 7, search 21) — about 0.7 s of CPU per 800x600 frame here, far too slow for
// a live stream; the fast alternatives are bilateral (cv::bilateralFilter, diameter d,
// sigma_color, sigma_space) and median (ksize). none passes the image through, so the node can
// stay in a graph and be switched off with one --set.
//
// Inputs: image (Mat 8UC3/8UC1)   Outputs: image (Mat, same type)
// Parameters: method, h, template_size, search_size, d, sigma_color, sigma_space, ksize
//
//   - id: denoise
//     type: denoise
//     inputs: { image: vignette.image }
//     params: { method: bilateral }
#pragma once

#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct DenoiseParams {
  std::string method = "bilateral";
  double h = 8;
  int template_size = 7, search_size = 21;
  int d = 5;
  double sigma_color = 30, sigma_space = 5;
  int ksize = 3;
};

class Denoise final : public Node {
 public:
  using Params = DenoiseParams;
  static NodeSpec spec();
  explicit Denoise(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
