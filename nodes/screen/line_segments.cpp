#include "nodes/screen/line_segments.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/fast_line_detector.hpp>

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec LineSegmentsNode::spec() {
  return SpecBuilder<LineSegmentsNode>("line_segments", "screen")
      .summary(
          "Straight line segments (FastLineDetector on a downscaled copy), in the input's pixel "
          "coordinates; with a region, only near it.")
      .reference(
          "replaces 002_... Sec. II-C (Canny + probabilistic Hough) for speed on real frames")
      .input<cv::Mat>("image", "8UC3 BGR or 8UC1 frame", {"8UC3", "8UC1"})
      .optional_input<ScreenQuad>("region",
                                  "last frame's screen (feedback @prev): search only near it")
      .output<LineSegments>("lines", "the segments found")
      .param(&Params::scale, "scale", "downscale factor before detection", 1, 16)
      .param(&Params::min_length_px, "min_length_px", "shortest segment kept, in input pixels", 1,
             10000)
      .param(&Params::canny_low, "canny_low", "the detector's Canny low threshold", 0, 1000)
      .param(&Params::canny_high, "canny_high", "the detector's Canny high threshold", 0, 1000)
      .param(&Params::search_margin_frac, "search_margin_frac",
             "with a region: search its box grown by this fraction of its size", 0, 10)
      .parallel()
      .example(
          "- id: segments\n  type: line_segments\n"
          "  inputs: { image: camera.frame, region: screen.quad@prev }\n  params: { scale: 4 }")
      .check([](const Params& p) {
        return rules::not_above("canny_low", p.canny_low, "canny_high", p.canny_high);
      })
      .build();
}

void LineSegmentsNode::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.type() != CV_8UC3 && img.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected 8UC3 or 8UC1, got " + describe_mat(img));
  const auto* region = ctx.get<ScreenQuad>("region");
  const cv::Rect box = region ? region->search_box(p_.search_margin_frac, img.size())
                              : cv::Rect(0, 0, img.cols, img.rows);
  LineSegments out;
  out.image_size = img.size();
  if (box.width < 2 * p_.scale || box.height < 2 * p_.scale) {
    ctx.emit("lines", std::move(out));
    return;
  }
  cv::Mat grey;
  if (img.type() == CV_8UC3)
    cv::cvtColor(img(box), grey, cv::COLOR_BGR2GRAY);
  else
    grey = img(box);
  cv::Mat small;
  const cv::Size size(box.width / p_.scale, box.height / p_.scale);
  cv::resize(grey, small, size, 0, 0, cv::INTER_AREA);
  const int min_len = std::max(2, cvRound(p_.min_length_px / p_.scale));
  // The detector is cheap to make and keeps no state between calls; one per call keeps the
  // node safe to run on several frames at once.
  auto fld =
      cv::ximgproc::createFastLineDetector(min_len, 1.414f, p_.canny_low, p_.canny_high, 3, false);
  std::vector<cv::Vec4f> found;
  fld->detect(small, found);
  // Pixel centres: small pixel i covers input pixels [i*s, (i+1)*s), centred at i*s + (s-1)/2.
  const float s = static_cast<float>(box.width) / size.width;
  const float sy = static_cast<float>(box.height) / size.height;
  const float ox = box.x + (s - 1) / 2, oy = box.y + (sy - 1) / 2;
  out.lines.reserve(found.size());
  for (const auto& l : found)
    out.lines.emplace_back(l[0] * s + ox, l[1] * sy + oy, l[2] * s + ox, l[3] * sy + oy);
  ctx.emit("lines", std::move(out));
}

HF_REGISTER_NODE(LineSegmentsNode)

}  // namespace hf::nodes
