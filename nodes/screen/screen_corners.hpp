// screen_corners: the four screen corners TL, TR, BR, BL from the intersection grid (002_...,
// Sec. II-D "Corner Extraction").
//   select: extreme — the paper's rule: the intersections with the smallest x + y (TL), largest
//     x - y (TR), largest x + y (BR) and largest y - x (BL).
//   select: contrast — for scenes with straight edges outside the screen (desk, walls, the
//     laptop base), where the extremes are those edges' crossings: every quadrilateral formed by
//     two horizontal and two vertical lines is scored by the grey-level step across its four
//     edges (mean inside minus mean outside at edge_offset_px, sampled along each edge); the
//     score is the weakest edge's step, so all four edges must bound a bright area in a darker
//     frame (a lit display in its bezel). The best quadrilateral scoring at least min_contrast
//     wins. Needs the image input.
//   select: support — for real scenes where the display shows dark or busy content: the
//     largest such quadrilateral whose every side lies on edge pixels (within 1 px) along at
//     least min_support of its length. Needs the edges input (the Canny map).
// Either way a quadrilateral that is not convex, not in TL/TR/BR/BL order, or has a side
// shorter than min_side_frac x the smaller image side is no screen: an empty packet.
//
// Inputs: points (LineIntersections), image (optional; Mat 8UC3/8UC1, needed by contrast),
//   edges (optional; Mat 8UC1, needed by support)
// Outputs: quad (ScreenQuad)
// Parameters: select, min_side_frac, min_contrast, min_support, edge_offset_px, max_lines
//
//   - id: corners
//     type: screen_corners
//     inputs: { points: crossings.points, image: camera.frame }
//     params: { select: contrast, min_contrast: 25 }
#pragma once

#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct ScreenCornersParams {
  std::string select = "contrast";
  double min_side_frac = 0.1;
  double min_contrast = 25;
  double min_support = 0.8;
  int edge_offset_px = 3;
  int max_lines = 40;
};

class ScreenCorners final : public Node {
 public:
  using Params = ScreenCornersParams;
  static NodeSpec spec();
  explicit ScreenCorners(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
