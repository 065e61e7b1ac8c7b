#include "nodes/screen/line_filter.hpp"

#include <cmath>

#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec LineFilter::spec() {
  return SpecBuilder<LineFilter>("line_filter", "screen")
      .summary(
          "Splits segments into near-horizontal and near-vertical, dropping short and oblique "
          "ones.")
      .reference("002_... (ESP32 first-person system), Sec. II-C, Line Fitting and Extension")
      .input<LineSegments>("lines", "Hough segments")
      .output<OrientedLines>("lines", "horizontal and vertical segments")
      .param(&Params::max_angle_deg, "max_angle_deg",
             "largest deviation from 0 or 90 degrees (degrees)", 0, 45)
      .param(&Params::min_length_frac, "min_length_frac",
             "shortest segment, as a fraction of the image side it runs along", 0, 1)
      .parallel()
      .example(
          "- id: oriented\n  type: line_filter\n  inputs: { lines: hough.lines }\n"
          "  params: { max_angle_deg: 10, min_length_frac: 0.1 }")
      .build();
}

void LineFilter::process(ProcessContext& ctx) {
  const auto& in = ctx.require<LineSegments>("lines");
  OrientedLines out;
  out.image_size = in.image_size;
  for (const auto& l : in.lines) {
    const double dx = l[2] - l[0], dy = l[3] - l[1];
    const double len = std::hypot(dx, dy);
    // Folded to [0, 90]: 0 = horizontal, 90 = vertical, whatever the endpoint order.
    const double deg = std::atan2(std::abs(dy), std::abs(dx)) * 180.0 / CV_PI;
    if (deg <= p_.max_angle_deg && len >= p_.min_length_frac * in.image_size.width)
      out.horizontal.push_back(l);
    else if (90.0 - deg <= p_.max_angle_deg && len >= p_.min_length_frac * in.image_size.height)
      out.vertical.push_back(l);
  }
  ctx.emit("lines", std::move(out));
}

HF_REGISTER_NODE(LineFilter)

}  // namespace hf::nodes
