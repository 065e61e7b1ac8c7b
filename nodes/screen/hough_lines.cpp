#include "nodes/screen/hough_lines.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec HoughLines::spec() {
  return SpecBuilder<HoughLines>("hough_lines", "screen")
      .summary("Probabilistic Hough transform: line segments with a minimum length and gap.")
      .reference("002_... (ESP32 first-person system), Sec. II-C, Hough Transformation")
      .input<cv::Mat>("edges", "8UC1 edge map", {"8UC1"})
      .optional_input<ScreenQuad>("region",
                                  "last frame's region (feedback roi.region@prev): search near it")
      .output<LineSegments>("lines", "the segments found")
      .param(&Params::rho, "rho", "distance resolution (px)", 0.1, 100)
      .param(&Params::theta_deg, "theta_deg", "angle resolution (degrees)", 0.05, 45)
      .param(&Params::threshold, "threshold", "accumulator votes a line needs", 1, 100000)
      .param(&Params::min_length_frac, "min_length_frac",
             "shortest segment, as a fraction of the image width", 0, 1)
      .param(&Params::max_gap, "max_gap", "largest gap bridged within a segment (px)", 0, 10000)
      .param(&Params::search_margin_frac, "search_margin_frac",
             "with a region: search its box grown by this fraction of its size", 0, 10)
      .param(&Params::band_frac, "band_frac",
             "with a region: only edges within this fraction of its smaller side from its sides "
             "vote (0 = the whole box)",
             0, 10)
      .parallel()
      .example(
          "- id: hough\n  type: hough_lines\n  inputs: { edges: edges.edges }\n"
          "  params: { threshold: 80, min_length_frac: 0.15, max_gap: 25 }")
      .build();
}

void HoughLines::process(ProcessContext& ctx) {
  const cv::Mat& edges = require_mat(ctx, "edges", CV_8UC1);
  const auto* region = ctx.get<ScreenQuad>("region");
  const cv::Rect search = region ? region->search_box(p_.search_margin_frac, edges.size())
                                 : cv::Rect(0, 0, edges.cols, edges.rows);
  cv::Mat votes = edges(search);
  if (region && p_.band_frac > 0) {
    // The band around the region's sides, in the box's coordinates.
    const int half =
        std::max(1, cvRound(p_.band_frac * std::min(region->width(), region->height())));
    cv::Mat band = cv::Mat::zeros(search.size(), CV_8UC1);
    std::vector<cv::Point> quad;
    for (const cv::Point2f& c : region->corners)
      quad.emplace_back(cvRound(c.x) - search.x, cvRound(c.y) - search.y);
    cv::polylines(band, std::vector<std::vector<cv::Point>>{quad}, true, 255, 2 * half + 1);
    cv::Mat kept;
    cv::bitwise_and(votes, band, kept);
    votes = kept;
  }
  std::vector<cv::Vec4i> raw;
  // The length limit stays relative to the whole image, so a search box does not change it.
  cv::HoughLinesP(votes, raw, p_.rho, p_.theta_deg * CV_PI / 180.0, p_.threshold,
                  p_.min_length_frac * edges.cols, p_.max_gap);
  LineSegments out;
  out.image_size = edges.size();
  out.lines.reserve(raw.size());
  const float ox = static_cast<float>(search.x), oy = static_cast<float>(search.y);
  for (const auto& l : raw) out.lines.emplace_back(l[0] + ox, l[1] + oy, l[2] + ox, l[3] + oy);
  ctx.emit("lines", std::move(out));
}

HF_REGISTER_NODE(HoughLines)

}  // namespace hf::nodes
