#include "nodes/skin/skin_mask.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec SkinMask::spec() {
  return SpecBuilder<SkinMask>("skin_mask", "skin")
      .summary("YCbCr skin threshold (eq. (1)) with morphological opening and closing.")
      .reference("Ng, Tan, Wong, Sec. III-B, eq. (1)")
      .input<cv::Mat>("image", "8UC3 BGR image")
      .output<cv::Mat>("mask", "8UC1 skin mask (255 = skin)")
      .param(&Params::cb_min, "cb_min", "lowest skin Cb", 0, 255)
      .param(&Params::cb_max, "cb_max", "highest skin Cb", 0, 255)
      .param(&Params::cr_min, "cr_min", "lowest skin Cr", 0, 255)
      .param(&Params::cr_max, "cr_max", "highest skin Cr", 0, 255)
      .param(&Params::open_px, "open_px", "opening kernel size (removes specks; 0 = none)", 0, 51)
      .param(&Params::close_px, "close_px", "closing kernel size (fills gaps; 0 = none)", 0, 51)
      .parallel()
      .example(
          "- id: skin_left\n  type: skin_mask\n  inputs: { image: rect_left.image }\n"
          "  params: { cb_min: 77, cb_max: 127, cr_min: 133, cr_max: 173 }")
      .build();
}

SkinMask::SkinMask(const Params& p) : p_(p) {
  if (p_.cb_min > p_.cb_max || p_.cr_min > p_.cr_max)
    throw ConfigError("skin_mask: cb_min/cr_min must not exceed cb_max/cr_max");
}

cv::Mat skin_mask_ycbcr(const cv::Mat& bgr, const SkinMaskParams& p) {
  cv::Mat ycrcb, mask;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);  // channel order Y, Cr, Cb
  cv::inRange(ycrcb, cv::Scalar(0, p.cr_min, p.cb_min), cv::Scalar(255, p.cr_max, p.cb_max), mask);
  if (p.open_px > 1)
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.open_px, p.open_px}));
  if (p.close_px > 1)
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.close_px, p.close_px}));
  return mask;
}

void SkinMask::process(ProcessContext& ctx) {
  ctx.emit("mask", skin_mask_ycbcr(require_mat(ctx, "image", CV_8UC3), p_));
}

HF_REGISTER_NODE(SkinMask)

}  // namespace hf::nodes
