#include "nodes/screen/canny_edges.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec CannyEdges::spec() {
  return SpecBuilder<CannyEdges>("canny_edges", "screen")
      .summary("Grey, Gaussian blur, then Canny: the edge map the Hough transform votes on.")
      .reference("002_... (ESP32 first-person system), Sec. II-C, Canny Edge Detection")
      .input<cv::Mat>("image", "8UC3 BGR or 8UC1 image")
      .output<cv::Mat>("edges", "8UC1 edge map (255 = edge)")
      .param(&Params::blur_ksize, "blur_ksize", "Gaussian kernel size (odd; 0 or 1 = no blur)", 0,
             31)
      .param(&Params::low, "low", "hysteresis low threshold", 0, 10000)
      .param(&Params::high, "high", "hysteresis high threshold", 0, 10000)
      .param(&Params::aperture, "aperture", "Sobel aperture (3, 5 or 7)", 3, 7)
      .param(&Params::l2_gradient, "l2_gradient", "use the L2 gradient magnitude")
      .parallel()
      .example(
          "- id: edges\n  type: canny_edges\n  inputs: { image: camera.frame }\n"
          "  params: { blur_ksize: 5, low: 50, high: 150 }")
      .build();
}

CannyEdges::CannyEdges(const Params& p) : p_(p) {
  if (p_.blur_ksize > 1 && p_.blur_ksize % 2 == 0)
    throw ConfigError("canny_edges: blur_ksize must be odd");
  if (p_.aperture % 2 == 0) throw ConfigError("canny_edges: aperture must be 3, 5 or 7");
  if (p_.low > p_.high) throw ConfigError("canny_edges: low must not exceed high");
}

void CannyEdges::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  cv::Mat grey;
  if (img.type() == CV_8UC3)
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  else if (img.type() == CV_8UC1)
    grey = img;
  else
    check_mat(img, CV_8UC3, "input 'image'");
  if (p_.blur_ksize > 1) cv::GaussianBlur(grey, grey, {p_.blur_ksize, p_.blur_ksize}, 0);
  cv::Mat edges;
  cv::Canny(grey, edges, p_.low, p_.high, p_.aperture, p_.l2_gradient);
  ctx.emit("edges", std::move(edges));
}

HF_REGISTER_NODE(CannyEdges)

}  // namespace hf::nodes
