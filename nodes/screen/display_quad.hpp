// display_quad: the lit display area's four corners (TL, TR, BR, BL) from line segments and the
// frame, or nothing when no candidate is convincing: a wrong screen region is worse than none.
// The screen-region stage of the egocentric system (002_..., Sec. II-C..E) on real frames, where
// the seed's intersections-and-Harris chain picks the lid, a monitor behind or a window.
//   1. Lines: segments within `merge_px` and 5 degrees of one line are one line; each line keeps
//      the parts of it its segments cover.
//   2. Candidates: every pair of near-horizontal and pair of near-vertical lines (within
//      `max_tilt_deg`) whose crossings lie inside the frame, make a convex quadrilateral at least
//      `min_width_frac` of the frame wide, with a width/height ratio in [min_aspect, max_aspect]
//      and every side covered by segments along at least `min_coverage` of it; the `candidates`
//      largest (weighted by closeness to the frame's centre: the wearer looks at the screen).
//   3. Each candidate's sides are moved onto the lit picture's edge (`fit`, display_edges.hpp:
//      `sides` fits one gently bowed curve per side to the lit edge measured on 8 stretches of
//      it, through most of them, so that dark content or a window's edge over part of a side
//      does not bend it; `corners`, the default, a line near each corner; sides_then_corners
//      tries sides, then corners) and checked on grey-level profiles: the width/height ratio
//      (`max_aspect`; a 16:9 picture is 1.78, a quad cut short by a video's dark control bar is
//      wider: 2 rejects those, but see benchmarks/README), every side supported along
//      `min_side_support` of it, both sides at every corner near the corner (`min_corner_support`:
//      a display's sides meet at its corners, where a wrong quadrilateral's cross), the picture not
//      uniform and brighter than its bezel (`min_lit_contrast`: a switched-off display's
//      reflections and a hand in front of it give spread, not light).
//   4. Of those that pass, the largest weighted by its weakest side's support squared.
// With a prior (the last frame's quad, feedback @prev) the prior is refined and checked first,
// with less support asked of it (a hand over the display hides parts of it), and the candidates
// are searched only when it fails.
//
// Inputs: lines (LineSegments), image (Mat 8UC3 BGR or 8UC1, the frame the lines came from),
//   prior (optional ScreenQuad)
// Outputs: quad (ScreenQuad; empty = no screen; score = weakest side's support)
// Parameters: merge_px, max_tilt_deg, min_coverage, min_width_frac, min_aspect, max_aspect,
//   candidates, fit, fit_tol_px, step, dark_frac, min_side_support, min_mean_support,
//   min_corner_support, track_side_support, track_mean_support, min_interior_std, min_lit_contrast,
//   debug
//
//   - id: screen
//     type: display_quad
//     inputs: { lines: segments.lines, image: camera.frame, prior: screen.quad@prev }
#pragma once

#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct DisplayQuadParams {
  double merge_px = 6;
  double max_tilt_deg = 25;
  double min_coverage = 0.3;
  double min_width_frac = 0.12;
  double min_aspect = 1.0, max_aspect = 2.6;
  double max_opposite_deg = 8;
  int candidates = 60;
  std::string fit = "corners";
  double fit_tol_px = 1.2;
  double step = 6;
  double dark_frac = 0.5;
  double min_side_support = 0.5;
  double min_mean_support = 0.6;
  double track_side_support = 0.3;
  double min_corner_support = 0.5;
  double track_mean_support = 0.4;
  double min_interior_std = 8;
  double min_lit_contrast = 25;
  bool debug = false;
};

class DisplayQuad final : public Node {
 public:
  using Params = DisplayQuadParams;
  static NodeSpec spec();
  explicit DisplayQuad(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
