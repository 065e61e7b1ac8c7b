// hand_contour: the hand candidate of one view (Ng, Tan, Wong, 000_..., Sec. III-B). Among the
// outer contours of the skin mask, only those with perimeter > min_perimeter (100 px) and area >
// min_area (300 px^2) are candidates; none = an empty packet ("no hand").
//   select: largest_perimeter — the paper's rule: the candidate with the largest perimeter.
//   select: finger_defects — for scenes where another skin region (a face) is larger than the
//     hand: the candidate with the most convexity defects deeper than defect_depth_px (the gaps
//     between spread fingers; a face or arm has none or one), largest perimeter on ties; a
//     candidate needs at least min_finger_defects of them, else no hand.
//   select: largest_area — the candidate with the largest area (a motion-gated mask, where
//     the long thin streaks of a moving background edge outdo the hand in perimeter).
//
// The chosen contour carries its convex hull (HandContour::hull), which hand_features reuses.
//
// track (optional, HandContour: this node's own contour@prev): only the window around the hand
// found in the previous frame (its bounding box + track_margin_px, see track_window()) is
// searched; no hand there = the whole mask. A hand that moved partly out of the window is cut at
// its edge for that frame, and the next window (its box + the margin) takes it in again. (Giving
// no hand for a cut contour instead lost frames: on seed 4's palm_pose the hand is often merged
// with a skin-coloured background blob that reaches past any window; detection 0.63 -> 0.50.)
// With skin_mask's (and stereo_rectify's) `track` on the same window.
//
// Inputs: mask (Mat 8UC1), track (HandContour, optional)   Outputs: contour (HandContour)
// Parameters: min_perimeter, min_area, select, defect_depth_px, min_finger_defects,
//   track_margin_px
//
//   - id: contour_left
//     type: hand_contour
//     inputs: { mask: skin_left.mask }
//     params: { select: largest_perimeter }
#pragma once

#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct HandContourParams {
  double min_perimeter = 100, min_area = 300;
  std::string select = "largest_perimeter";
  double defect_depth_px = 20;
  int min_finger_defects = 3;
  int track_margin_px = 32;
};

class HandContourNode final : public Node {
 public:
  using Params = HandContourParams;
  static NodeSpec spec();
  explicit HandContourNode(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
