#include "nodes/preprocess/vignette_correct.hpp"

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec VignetteCorrect::spec() {
  return SpecBuilder<VignetteCorrect>("vignette_correct", "preprocess")
      .summary(
          "Vignette correction: gain 1 + k d^2 with d the normalised distance from the "
          "centre.")
      .reference("002_... (ESP32 first-person system), Sec. II-A, Pre-Processing")
      .input<cv::Mat>("image", "8UC3 or 8UC1 image", {"8UC3", "8UC1"})
      .output<cv::Mat>("image", "corrected image")
      .param(&Params::k, "k", "gain at the corners minus one", 0, 10)
      .parallel()
      .example(
          "- id: vignette\n  type: vignette_correct\n  inputs: { image: gamma.image }\n"
          "  params: { k: 0.65 }")
      .build();
}

cv::Mat VignetteCorrect::gain_for(cv::Size size, int channels) {
  std::lock_guard lock(mu_);
  if (gain_.size() == size && gain_.channels() == channels) return gain_;
  cv::Mat g(size, CV_32F);
  const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
  const double r2 = cx * cx + cy * cy;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      g.at<float>(y, x) =
          static_cast<float>(1.0 + p_.k * ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2);
  if (channels == 3) cv::merge(std::vector<cv::Mat>{g, g, g}, g);
  gain_ = g;
  return gain_;
}

void VignetteCorrect::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.type() != CV_8UC1) check_mat(img, CV_8UC3, "input 'image'");
  const cv::Mat gain = gain_for(img.size(), img.channels());
  cv::Mat f, out;
  img.convertTo(f, CV_32F);
  cv::multiply(f, gain, f);
  f.convertTo(out, img.type());
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(VignetteCorrect)

}  // namespace hf::nodes
