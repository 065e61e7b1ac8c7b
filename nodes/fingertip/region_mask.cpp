#include "nodes/fingertip/region_mask.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec RegionMask::spec() {
  return SpecBuilder<RegionMask>("region_mask", "fingertip")
      .summary("Restricts a mask to the inside of the screen region.")
      .reference("002_... (ESP32 first-person system), Sec. II-F")
      .input<cv::Mat>("mask", "8UC1 mask (e.g. skin)", {"8UC1"})
      .optional_input<ScreenQuad>("region", "the region of interest")
      .output<cv::Mat>("mask", "8UC1 mask inside the region", {"8UC1"})
      .param(&Params::inset_px, "inset_px", "shrink the region by this much (px)", 0, 100)
      .param(&Params::require_region, "require_region",
             "an empty region leaves nothing of the mask (else the whole mask passes)")
      .parallel()
      .example(
          "- id: inroi\n  type: region_mask\n  inputs: { mask: skin.mask, region: roi.region }\n"
          "  params: { inset_px: 2, require_region: true }")
      .build();
}

void RegionMask::process(ProcessContext& ctx) {
  const cv::Mat& mask = require_mat(ctx, "mask", CV_8UC1);
  const auto* region = ctx.get<ScreenQuad>("region");
  if (!region) {
    // No region, nothing inside it: an all-zero mask keeps downstream nodes fed.
    ctx.emit("mask", p_.require_region ? cv::Mat(cv::Mat::zeros(mask.size(), CV_8UC1)) : mask);
    return;
  }
  cv::Mat poly = cv::Mat::zeros(mask.size(), CV_8UC1);
  std::vector<cv::Point> pts;
  for (const auto& c : region->corners) pts.emplace_back(cvRound(c.x), cvRound(c.y));
  cv::fillConvexPoly(poly, pts, cv::Scalar(255));
  if (p_.inset_px > 0)
    cv::erode(
        poly, poly,
        cv::getStructuringElement(cv::MORPH_RECT, {2 * p_.inset_px + 1, 2 * p_.inset_px + 1}));
  cv::Mat out;
  cv::bitwise_and(mask, poly, out);
  ctx.emit("mask", std::move(out));
}

HF_REGISTER_NODE(RegionMask)

}  // namespace hf::nodes
