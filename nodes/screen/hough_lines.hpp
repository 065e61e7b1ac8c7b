// hough_lines: straight segments of an edge map by the probabilistic Hough transform
// (002_..., Sec. II-C "Hough Transformation"; cv::HoughLinesP). Public code: rho 1 px, theta
// 1 degree, threshold 80 votes, minimum length 0.15 x the image width, maximum gap 25 px.
// Given the last frame's region (a feedback edge, roi.region@prev) the transform searches only
// that region's bounding box grown by search_margin_frac of its size on each side: the screen
// moves little between frames, and most of the vote cost is the desk's texture elsewhere.
// Without a region (first frame, screen lost) it searches the whole image. With band_frac > 0
// (and a region) only the edge pixels within band_frac x the region's smaller side of its four
// sides vote: the screen's border lines move little between frames, while the screen's content
// and the desk inside the box are most of the votes.
//
// Inputs: edges (Mat 8UC1), region (optional ScreenQuad)   Outputs: lines (LineSegments)
// Parameters: rho, theta_deg, threshold, min_length_frac (of the width), max_gap,
//   search_margin_frac, band_frac
//
//   - id: hough
//     type: hough_lines
//     inputs: { edges: edges.edges, region: roi.region@prev }
//     params: { threshold: 80, min_length_frac: 0.15, max_gap: 25 }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct HoughLinesParams {
  double rho = 1, theta_deg = 1;
  int threshold = 80;
  double min_length_frac = 0.15;
  double max_gap = 25;
  double search_margin_frac = 0.25;
  double band_frac = 0;
};

class HoughLines final : public Node {
 public:
  using Params = HoughLinesParams;
  static NodeSpec spec();
  explicit HoughLines(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
