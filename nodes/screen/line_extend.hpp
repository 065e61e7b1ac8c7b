// line_extend: extends every horizontal and vertical segment to the image borders with its
// linear model (002_..., Sec. II-C "Line Fitting and Extension"): horizontal lines run from x = 0
// to x = width - 1, vertical ones from y = 0 to y = height - 1. Lines whose extended endpoints
// both lie within merge_px of a longer line's are the same image edge voted twice (the two sides
// of a thick edge); only the longest original segment of such a group is kept.
//
// Inputs: lines (OrientedLines)   Outputs: lines (OrientedLines, extended = true)
// Parameters: merge_px (0 = keep duplicates)
//
//   - id: extended
//     type: line_extend
//     inputs: { lines: oriented.lines }
//     params: { merge_px: 2 }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct LineExtendParams {
  double merge_px = 2;
};

class LineExtend final : public Node {
 public:
  using Params = LineExtendParams;
  static NodeSpec spec();
  explicit LineExtend(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
