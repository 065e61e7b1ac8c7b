#include "nodes/preprocess/unsharp_mask.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec UnsharpMask::spec() {
  return SpecBuilder<UnsharpMask>("unsharp_mask", "preprocess")
      .summary("Unsharp-mask sharpening: amount x I - (amount - 1) x Gaussian(I).")
      .reference("002_... (ESP32 first-person system), Sec. II-A, Pre-Processing")
      .input<cv::Mat>("image", "8UC3 or 8UC1 image", {"8UC3", "8UC1"})
      .output<cv::Mat>("image", "sharpened image")
      .param(&Params::amount, "amount", "weight of the image (1 = unchanged)", 1, 20)
      .param(&Params::sigma, "sigma", "Gaussian sigma (px)", 0.1, 50)
      .parallel()
      .example(
          "- id: sharpen\n  type: unsharp_mask\n  inputs: { image: denoise.image }\n"
          "  params: { amount: 1.6, sigma: 1.2 }")
      .build();
}

void UnsharpMask::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.type() != CV_8UC1) check_mat(img, CV_8UC3, "input 'image'");
  cv::Mat blur, out;
  cv::GaussianBlur(img, blur, {0, 0}, p_.sigma);
  cv::addWeighted(img, p_.amount, blur, 1.0 - p_.amount, 0, out);
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(UnsharpMask)

}  // namespace hf::nodes
