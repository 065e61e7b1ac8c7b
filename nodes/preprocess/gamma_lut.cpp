#include "nodes/preprocess/gamma_lut.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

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
      .param(&Params::target_mean, "target_mean",
             "0: the fixed gamma; else each frame's gamma maps its mean intensity (0..1) to this",
             0.0, 0.99)
      .param(&Params::max_gamma, "max_gamma",
             "with target_mean: the per-frame gamma stays within [1/this, this]", 1.0, 20.0)
      .parallel()
      .example(
          "- id: gamma\n  type: gamma_lut\n  inputs: { image: camera.frame }\n"
          "  params: { gamma: 1.25 }")
      .build();
}

cv::Mat gamma_table(double gamma) {
  cv::Mat lut(1, 256, CV_8U);
  for (int i = 0; i < 256; ++i)
    lut.at<uchar>(i) = cv::saturate_cast<uchar>(255.0 * std::pow(i / 255.0, 1.0 / gamma));
  return lut;
}

double auto_gamma(const cv::Mat& img, double target, double max_gamma) {
  if (img.empty() || img.depth() != CV_8U || !(target > 0 && target < 1)) return 1.0;
  const int cn = img.channels();
  uint64_t sum = 0, n = 0;
  for (int y = 0; y < img.rows; y += 4) {
    const uchar* row = img.ptr<uchar>(y);
    for (int x = 0; x < img.cols; x += 4)
      for (int c = 0; c < cn; ++c) sum += row[x * cn + c];
    n += static_cast<uint64_t>((img.cols + 3) / 4) * cn;
  }
  const double m = static_cast<double>(sum) / (255.0 * static_cast<double>(n));
  if (!(m > 0 && m < 1)) return 1.0;
  return std::clamp(std::log(m) / std::log(target), 1.0 / max_gamma, max_gamma);
}

GammaLut::GammaLut(const Params& p) : p_(p), lut_(gamma_table(p.gamma)) {}

void GammaLut::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.depth() != CV_8U) check_mat(img, CV_8UC3, "input 'image'");
  cv::Mat out;
  if (p_.target_mean > 0)
    cv::LUT(img, gamma_table(auto_gamma(img, p_.target_mean, p_.max_gamma)), out);
  else
    cv::LUT(img, lut_, out);
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(GammaLut)

}  // namespace hf::nodes
