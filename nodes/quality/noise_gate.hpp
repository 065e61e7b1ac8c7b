// noise_gate: rejects noisy frames by their high-frequency residual (002_..., Sec. II-A
// "High-Frequency Residual for Noise Detection": R = I - G_sigma(I), the Gaussian removing the
// structure and leaving sensor noise). The score is the mean |R| of the grey image. Public code:
// noisy when the score exceeds 1.10 x the mean over the calibration set. That mean is computed at
// open() over every image of reference_glob; without one it is the running mean of the frames seen
// so far (this one included), so the first frames are judged against few others.
//
// Inputs: image (Mat 8UC3/8UC1)
// Outputs: image (the same Mat, only when accepted), quality (FrameQuality, every frame)
// Parameters: factor, blur_ksize, reference_glob
//
//   - id: noise
//     type: noise_gate
//     inputs: { image: boards.left }
//     params: { factor: 1.10, reference_glob: "calibration/*.jpg" }
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct NoiseGateParams {
  double factor = 1.10;
  int blur_ksize = 5;
  std::string reference_glob;
};

// The mean absolute residual of the grey image against its Gaussian-smoothed copy.
double high_frequency_residual(const cv::Mat& image, int blur_ksize);

class NoiseGate final : public Node {
 public:
  using Params = NoiseGateParams;
  static NodeSpec spec();
  explicit NoiseGate(const Params& p);
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override;

 private:
  Params p_;
  double reference_ = -1;  // from reference_glob; < 0 = running mean
  double sum_ = 0;
  int64_t n_ = 0;
};

}  // namespace hf::nodes
