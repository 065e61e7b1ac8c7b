#include "nodes/screen/canny_edges.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec CannyEdges::spec() {
  return SpecBuilder<CannyEdges>("canny_edges", "screen")
      .summary("Grey, Gaussian blur, then Canny: the edge map the Hough transform votes on.")
      .reference("002_... (ESP32 first-person system), Sec. II-C, Canny Edge Detection")
      .input<cv::Mat>("image", "8UC3 BGR or 8UC1 image", {"8UC3", "8UC1"})
      .optional_input<ScreenQuad>(
          "region", "the last frame's region (roi.region@prev): only hough_lines' search box")
      .output<cv::Mat>("edges", "8UC1 edge map (255 = edge; 0 outside the search box)", {"8UC1"})
      .param(&Params::blur_ksize, "blur_ksize", "Gaussian kernel size (odd; 0 or 1 = no blur)", 0,
             31)
      .param(&Params::low, "low", "hysteresis low threshold", 0, 10000)
      .param(&Params::high, "high", "hysteresis high threshold", 0, 10000)
      .param(&Params::aperture, "aperture", "Sobel aperture (3, 5 or 7)", 3, 7)
      .param(&Params::l2_gradient, "l2_gradient", "use the L2 gradient magnitude")
      .param(&Params::search_margin_frac, "search_margin_frac",
             "with a region: compute only its box grown by this fraction of its size (as "
             "hough_lines')",
             0, 10)
      .parallel()
      .example(
          "- id: edges\n  type: canny_edges\n  inputs: { image: camera.frame }\n"
          "  params: { blur_ksize: 5, low: 50, high: 150 }")
      .check([](const Params& p) { return rules::not_above("low", p.low, "high", p.high); })
      .check([](const Params& p) { return rules::odd("blur_ksize", p.blur_ksize, true); })
      .check([](const Params& p) { return rules::odd("aperture", p.aperture); })
      .build();
}

CannyEdges::CannyEdges(const Params& p) : p_(p) {}

void CannyEdges::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.type() != CV_8UC3 && img.type() != CV_8UC1) check_mat(img, CV_8UC3, "input 'image'");
  const cv::Rect all({0, 0}, img.size());
  cv::Rect box = all, padded = all;
  if (const auto* region = ctx.get<ScreenQuad>("region")) {
    box = region->search_box(p_.search_margin_frac, img.size());
    // The blur's and the Sobel's reach, and one pixel for the non-maximum suppression.
    const int r = std::max(p_.blur_ksize, 1) / 2 + p_.aperture / 2 + 1;
    padded = cv::Rect(box.x - r, box.y - r, box.width + 2 * r, box.height + 2 * r) & all;
  }
  cv::Mat grey;
  if (img.type() == CV_8UC3)
    cv::cvtColor(img(padded), grey, cv::COLOR_BGR2GRAY);
  else
    grey = img(padded);
  // Into a new image: an 8UC1 input is shared with other nodes and is not to be blurred in place.
  // (The padding supplies the box's real neighbours; the padded box's own border is the image's
  // border only where it reaches the image's edge.)
  cv::Mat smooth;
  if (p_.blur_ksize > 1)
    cv::GaussianBlur(grey, smooth, {p_.blur_ksize, p_.blur_ksize}, 0, 0,
                     cv::BORDER_DEFAULT | cv::BORDER_ISOLATED);
  else
    smooth = grey;
  cv::Mat local;
  cv::Canny(smooth, local, p_.low, p_.high, p_.aperture, p_.l2_gradient);
  if (padded == all) return ctx.emit("edges", std::move(local));
  cv::Mat edges = cv::Mat::zeros(img.size(), CV_8UC1);
  local(box - padded.tl()).copyTo(edges(box));
  ctx.emit("edges", std::move(edges));
}

HF_REGISTER_NODE(CannyEdges)

}  // namespace hf::nodes
