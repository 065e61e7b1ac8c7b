// lack_hand_locate: finds the hand to start tracking from (Lack 2014, Sec. 3.2 / 3.6.3). The
// thesis starts from the OpenNI click-gesture tracker, which we do not have; instead, while the
// previous frame's palm centre is missing (frame 0, after losing the hand or an undefined status),
// this node searches the working volume for the nearest connected depth region of hand size: its
// area in mm^2, the radius of its largest inscribed circle (the palm) in mm, and an area of at
// least `min_area_ratio` palm discs (a hand with its fingers, not a ball), and an outline that is
// mostly a depth step of `jump_mm` (an object in front of the scene, not a patch of the desk),
// not touching the left, top or right image edge (only the arm may leave the image, at the
// bottom).
// Once the palm is known
// the seed is the previous frame's palm centre (`palm.center@prev`), as the thesis uses the
// tracker point.
//
// Inputs: depth (Mat 16UC1, mm, 0 = no reading); palm (PalmCircle, optional, the previous
//   frame's palm via `@prev`)
// Outputs: seed (HandSeed; empty when no hand-sized region is found)
// Parameters: min_depth_mm, max_depth_mm (working volume), band_mm (depth extent of a region),
//   focal_px, min_area_mm2, max_area_mm2, min_palm_mm, max_palm_mm, min_area_ratio, jump_mm,
//   min_detached, whole, step (search subsampling)
//
//   - id: locate
//     type: lack_hand_locate
//     inputs: { depth: camera.depth, palm: palm.palm@prev }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct HandLocateParams {
  double min_depth_mm = 300;
  double max_depth_mm = 1500;
  double band_mm = 100;
  double focal_px = 525;
  double min_area_mm2 = 6000;
  double max_area_mm2 = 80000;
  double min_palm_mm = 18;
  double max_palm_mm = 60;
  double min_area_ratio = 2;
  double jump_mm = 60;
  double min_detached = 0.5;
  bool whole = true;
  int step = 4;
};

class HandLocate final : public Node {
 public:
  using Params = HandLocateParams;
  static NodeSpec spec();
  explicit HandLocate(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// The search alone (for tests): the seed of the nearest hand-sized region, if any.
bool locate_hand(const cv::Mat& depth_mm, const HandLocateParams& p, HandSeed& out);

}  // namespace hf::lack
