// line_filter: keeps the dominant horizontal and vertical structure (002_..., Sec. II-C "Line
// Fitting and Extension"): a segment's orientation theta = atan2(y2 - y1, x2 - x1) must lie within
// max_angle_deg of 0/180 degrees (horizontal) or 90 degrees (vertical), and its length
// L = |p2 - p1| must be at least min_length_frac x the image side it runs along (width for
// horizontal, height for vertical). Public code: 10 degrees, 0.1.
//
// Inputs: lines (LineSegments)   Outputs: lines (OrientedLines)
// Parameters: max_angle_deg, min_length_frac
//
//   - id: oriented
//     type: line_filter
//     inputs: { lines: hough.lines }
//     params: { max_angle_deg: 10, min_length_frac: 0.1 }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct LineFilterParams {
  double max_angle_deg = 10;
  double min_length_frac = 0.1;
};

class LineFilter final : public Node {
 public:
  using Params = LineFilterParams;
  static NodeSpec spec();
  explicit LineFilter(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
