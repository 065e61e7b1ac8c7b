// vignette_correct: undoes radial illumination fall-off of compact optics (002_..., Sec. II-A
// "Vignette correction": I' = I (1 + k d^2), d the distance from the image centre normalised to
// 1 at the corners). Public code: k = 0.65. The gain map is built once per image size.
//
// Inputs: image (Mat 8UC3/8UC1)   Outputs: image (Mat, same type)
// Parameters: k
//
//   - id: vignette
//     type: vignette_correct
//     inputs: { image: gamma.image }
//     params: { k: 0.65 }
#pragma once

#include <mutex>
#include <opencv2/core.hpp>

#include "core/node.hpp"

namespace hf::nodes {

struct VignetteCorrectParams {
  double k = 0.65;
};

class VignetteCorrect final : public Node {
 public:
  using Params = VignetteCorrectParams;
  static NodeSpec spec();
  explicit VignetteCorrect(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  cv::Mat gain_for(cv::Size size, int channels);
  Params p_;
  std::mutex mu_;  // parallel node: frames share the cached gain map
  cv::Mat gain_;   // CV_32FC(channels)
};

}  // namespace hf::nodes
