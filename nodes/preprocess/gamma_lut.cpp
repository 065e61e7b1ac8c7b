#include "nodes/preprocess/gamma_lut.hpp"

#include <cmath>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec GammaLut::spec() {
  return SpecBuilder<GammaLut>("gamma_lut", "preprocess")
      .summary("Gamma correction I' = 255 (I / 255)^(1 / gamma) by lookup table.")
      .reference("002_... (ESP32 first-person system), Sec. II-A, Pre-Processing")
      .input<cv::Mat>("image", "8-bit image")
      .output<cv::Mat>("image", "corrected image")
      .param(&Params::gamma, "gamma", "gamma (> 1 brightens mid-tones)", 0.05, 20)
      .parallel()
      .example(
          "- id: gamma\n  type: gamma_lut\n  inputs: { image: camera.frame }\n"
          "  params: { gamma: 1.25 }")
      .build();
}

GammaLut::GammaLut(const Params& p) : p_(p), lut_(1, 256, CV_8U) {
  for (int i = 0; i < 256; ++i)
    lut_.at<uchar>(i) = cv::saturate_cast<uchar>(255.0 * std::pow(i / 255.0, 1.0 / p_.gamma));
}

void GammaLut::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.depth() != CV_8U) check_mat(img, CV_8UC3, "input 'image'");
  cv::Mat out;
  cv::LUT(img, lut_, out);
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(GammaLut)

}  // namespace hf::nodes
