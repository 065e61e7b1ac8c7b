#include "nodes/screen/line_extend.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec LineExtend::spec() {
  return SpecBuilder<LineExtend>("line_extend", "screen")
      .summary(
          "Extends horizontal and vertical segments to the image borders, merging "
          "duplicates.")
      .reference("002_... (ESP32 first-person system), Sec. II-C, Line Fitting and Extension")
      .input<OrientedLines>("lines", "filtered segments")
      .output<OrientedLines>("lines", "border-to-border lines")
      .param(&Params::merge_px, "merge_px",
             "lines whose ends both lie this close are one edge (px; 0 = no merging)", 0, 100)
      .parallel()
      .example(
          "- id: extended\n  type: line_extend\n  inputs: { lines: oriented.lines }\n"
          "  params: { merge_px: 2 }")
      .build();
}

namespace {

// `horizontal`: y as a function of x across [0, w-1]; else x as a function of y across [0, h-1].
std::vector<cv::Vec4f> extend(const std::vector<cv::Vec4f>& in, bool horizontal, cv::Size size,
                              double merge_px) {
  std::vector<cv::Vec4f> ext;
  std::vector<double> len;
  for (const auto& l : in) {
    const double dx = l[2] - l[0], dy = l[3] - l[1];
    len.push_back(std::hypot(dx, dy));
    if (horizontal) {
      const double slope = dy / dx;  // |dx| > 0: the filter keeps only near-horizontal lines
      const double xe = size.width - 1.0;
      ext.emplace_back(0.f, static_cast<float>(l[1] - slope * l[0]), static_cast<float>(xe),
                       static_cast<float>(l[1] + slope * (xe - l[0])));
    } else {
      const double slope = dx / dy;
      const double ye = size.height - 1.0;
      ext.emplace_back(static_cast<float>(l[0] - slope * l[1]), 0.f,
                       static_cast<float>(l[0] + slope * (ye - l[1])), static_cast<float>(ye));
    }
  }
  std::vector<size_t> order(ext.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return len[a] > len[b]; });
  std::vector<cv::Vec4f> out;
  for (size_t i : order) {
    const cv::Vec4f& l = ext[i];
    const bool dup =
        merge_px > 0 && std::any_of(out.begin(), out.end(), [&](const cv::Vec4f& k) {
          const int c = horizontal ? 1 : 0;  // the coordinate that varies
          return std::abs(k[c] - l[c]) <= merge_px && std::abs(k[c + 2] - l[c + 2]) <= merge_px;
        });
    if (!dup) out.push_back(l);
  }
  return out;
}

}  // namespace

void LineExtend::process(ProcessContext& ctx) {
  const auto& in = ctx.require<OrientedLines>("lines");
  OrientedLines out;
  out.image_size = in.image_size;
  out.extended = true;
  out.horizontal = extend(in.horizontal, true, in.image_size, p_.merge_px);
  out.vertical = extend(in.vertical, false, in.image_size, p_.merge_px);
  ctx.emit("lines", std::move(out));
}

HF_REGISTER_NODE(LineExtend)

}  // namespace hf::nodes
