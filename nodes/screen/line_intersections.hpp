// line_intersections: the candidate corners (002_..., Sec. II-C "Line Intersection"): every
// horizontal line crossed with every vertical line by solving
//   [x2 - x1, x3 - x4; y2 - y1, y3 - y4] [t u]^T = [x3 - x1; y3 - y1],
// kept as a grid (horizontal x vertical) so a later step knows which two lines made each point.
// Points farther than margin_px outside the image are marked not inside.
//
// Inputs: lines (OrientedLines)   Outputs: points (LineIntersections)
// Parameters: margin_px
//
//   - id: crossings
//     type: line_intersections
//     inputs: { lines: extended.lines }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct LineIntersectionsParams {
  double margin_px = 0;
};

class LineIntersectionsNode final : public Node {
 public:
  using Params = LineIntersectionsParams;
  static NodeSpec spec();
  explicit LineIntersectionsNode(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
