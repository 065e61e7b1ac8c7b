#include "nodes/screen/line_intersections.hpp"

#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec LineIntersectionsNode::spec() {
  return SpecBuilder<LineIntersectionsNode>("line_intersections", "screen")
      .summary("Intersects every horizontal with every vertical line: the candidate corners.")
      .reference("002_... (ESP32 first-person system), Sec. II-C, Line Intersection")
      .input<OrientedLines>("lines", "horizontal and vertical lines (usually extended)")
      .output<LineIntersections>("points", "the intersection grid")
      .param(&Params::margin_px, "margin_px",
             "points up to this far outside the image still count as inside (px)", 0, 10000)
      .parallel()
      .example("- id: crossings\n  type: line_intersections\n  inputs: { lines: extended.lines }")
      .build();
}

void LineIntersectionsNode::process(ProcessContext& ctx) {
  const auto& in = ctx.require<OrientedLines>("lines");
  LineIntersections out;
  out.image_size = in.image_size;
  out.horizontal = static_cast<int>(in.horizontal.size());
  out.vertical = static_cast<int>(in.vertical.size());
  const float m = static_cast<float>(p_.margin_px);
  for (const auto& h : in.horizontal) {
    for (const auto& v : in.vertical) {
      cv::Point2f p;
      const bool ok = intersect_lines(h, v, p);
      out.points.push_back(p);
      out.inside.push_back(ok && p.x >= -m && p.y >= -m && p.x <= in.image_size.width - 1 + m &&
                           p.y <= in.image_size.height - 1 + m);
    }
  }
  ctx.emit("points", std::move(out));
}

HF_REGISTER_NODE(LineIntersectionsNode)

}  // namespace hf::nodes
