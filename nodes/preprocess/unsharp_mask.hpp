// unsharp_mask: sharpening by unsharp masking (002_..., Sec. II-A: I_sharp = a I - (a - 1)
// G_sigma(I), raising edge contrast for contours and corners). Public code: amount a = 1.6,
// sigma 1.2.
//
// Inputs: image (Mat 8UC3/8UC1)   Outputs: image (Mat, same type)
// Parameters: amount, sigma
//
//   - id: sharpen
//     type: unsharp_mask
//     inputs: { image: denoise.image }
//     params: { amount: 1.6, sigma: 1.2 }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct UnsharpMaskParams {
  double amount = 1.6, sigma = 1.2;
};

class UnsharpMask final : public Node {
 public:
  using Params = UnsharpMaskParams;
  static NodeSpec spec();
  explicit UnsharpMask(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
