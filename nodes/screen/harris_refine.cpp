#include "nodes/screen/harris_refine.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec HarrisRefine::spec() {
  return SpecBuilder<HarrisRefine>("harris_refine", "screen")
      .summary("Refines each corner to the Harris response maximum in a small window.")
      .reference("002_... (ESP32 first-person system), Sec. II-D, Harris-Based Corner Refinement")
      .input<cv::Mat>("image", "8UC3 or 8UC1 frame", {"8UC3", "8UC1"})
      .input<ScreenQuad>("quad", "corners to refine")
      .output<ScreenQuad>("quad", "refined corners")
      .param(&Params::window_px, "window_px", "search half-width around each corner (px)", 0, 100)
      .param(&Params::block_size, "block_size", "Harris neighbourhood size", 2, 31)
      .param(&Params::ksize, "ksize", "Sobel aperture (odd)", 1, 31)
      .param(&Params::k, "k", "Harris free parameter", 0, 1)
      .parallel()
      .example(
          "- id: refined\n  type: harris_refine\n"
          "  inputs: { image: camera.frame, quad: corners.quad }\n  params: { window_px: 4 }")
      .check([](const Params& p) { return rules::odd("ksize", p.ksize); })
      .build();
}

HarrisRefine::HarrisRefine(const Params& p) : p_(p) {}

cv::Point2f harris_refine_point(const cv::Mat& grey, cv::Point2f corner,
                                const HarrisRefineParams& p) {
  // The patch carries a margin so the Harris response inside the window sees full neighbourhoods.
  const int margin = p.block_size + p.ksize;
  const int cx = cvRound(corner.x), cy = cvRound(corner.y);
  const cv::Rect want(cx - p.window_px - margin, cy - p.window_px - margin,
                      2 * (p.window_px + margin) + 1, 2 * (p.window_px + margin) + 1);
  const cv::Rect roi = want & cv::Rect(0, 0, grey.cols, grey.rows);
  if (roi.area() == 0) return corner;
  cv::Mat response;
  cv::cornerHarris(grey(roi), response, p.block_size, p.ksize, p.k);
  float best = 0;
  cv::Point arg(-1, -1);
  for (int y = cy - p.window_px; y <= cy + p.window_px; ++y) {
    for (int x = cx - p.window_px; x <= cx + p.window_px; ++x) {
      const int ry = y - roi.y, rx = x - roi.x;
      if (rx < 1 || ry < 1 || rx >= roi.width - 1 || ry >= roi.height - 1) continue;
      const float r = response.at<float>(ry, rx);
      if (r > best) best = r, arg = {rx, ry};
    }
  }
  if (arg.x < 0) return corner;
  auto offset = [](float l, float c, float r) {
    const float den = l - 2 * c + r;
    return den < 0 ? std::clamp(0.5f * (l - r) / den, -0.5f, 0.5f) : 0.f;
  };
  const float dx =
      offset(response.at<float>(arg.y, arg.x - 1), best, response.at<float>(arg.y, arg.x + 1));
  const float dy =
      offset(response.at<float>(arg.y - 1, arg.x), best, response.at<float>(arg.y + 1, arg.x));
  return {roi.x + arg.x + dx, roi.y + arg.y + dy};
}

void HarrisRefine::process(ProcessContext& ctx) {
  const auto* quad = ctx.get<ScreenQuad>("quad");
  if (!quad) return;
  const cv::Mat& img = require_mat(ctx, "image");
  cv::Mat grey;
  if (img.type() == CV_8UC3)
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  else
    check_mat(img, CV_8UC1, "input 'image'"), grey = img;
  ScreenQuad out = *quad;
  for (auto& c : out.corners) c = harris_refine_point(grey, c, p_);
  ctx.emit("quad", std::move(out));
}

HF_REGISTER_NODE(HarrisRefine)

}  // namespace hf::nodes
