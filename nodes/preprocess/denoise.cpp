#include "nodes/preprocess/denoise.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec Denoise::spec() {
  return SpecBuilder<Denoise>("denoise", "preprocess")
      .summary(
          "Edge-preserving denoising: non-local means (the paper's, slow), bilateral or "
          "median (fast), or none.")
      .reference("002_... (ESP32 first-person system), Sec. II-A, Pre-Processing")
      .input<cv::Mat>("image", "8UC3 or 8UC1 image", {"8UC3", "8UC1"})
      .output<cv::Mat>("image", "denoised image")
      .choice(&Params::method, "method", "the filter", {"nlm", "bilateral", "median", "none"})
      .param(&Params::h, "h", "nlm: filter strength", 0, 100)
      .param(&Params::template_size, "template_size", "nlm: template window (odd)", 1, 51)
      .param(&Params::search_size, "search_size", "nlm: search window (odd)", 1, 101)
      .param(&Params::d, "d", "bilateral: neighbourhood diameter", 1, 31)
      .param(&Params::sigma_color, "sigma_color", "bilateral: colour sigma", 0, 1000)
      .param(&Params::sigma_space, "sigma_space", "bilateral: space sigma", 0, 1000)
      .param(&Params::ksize, "ksize", "median: kernel size (odd)", 1, 31)
      .parallel()
      .example(
          "- id: denoise\n  type: denoise\n  inputs: { image: vignette.image }\n"
          "  params: { method: bilateral }")
      .check([](const Params& p) { return rules::odd("ksize", p.ksize); })
      .check([](const Params& p) { return rules::odd("template_size", p.template_size); })
      .check([](const Params& p) { return rules::odd("search_size", p.search_size); })
      .build();
}

Denoise::Denoise(const Params& p) : p_(p) {}

void Denoise::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.type() != CV_8UC1) check_mat(img, CV_8UC3, "input 'image'");
  if (p_.method == "none") return ctx.emit("image", img);
  cv::Mat out;
  const float h = static_cast<float>(p_.h);
  if (p_.method == "nlm" && img.channels() == 3)
    cv::fastNlMeansDenoisingColored(img, out, h, h, p_.template_size, p_.search_size);
  else if (p_.method == "nlm")
    cv::fastNlMeansDenoising(img, out, h, p_.template_size, p_.search_size);
  else if (p_.method == "bilateral")
    cv::bilateralFilter(img, out, p_.d, p_.sigma_color, p_.sigma_space);
  else
    cv::medianBlur(img, out, p_.ksize);
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(Denoise)

}  // namespace hf::nodes
