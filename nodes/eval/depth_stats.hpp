// How noisy a depth map is around the hand: the statistics issue 24 compares between the real
// Intel SR305 frames and the synthetic sensor's `depth_noise: sr305` preset. The hand is found the
// same way on both: the 8-connected readings within `band_mm` of the palm depth that hold the
// palm centre (within 4 palm radii), closed (5x5) and filled to a silhouette S.
//   rim_holes    missing readings in S's inner two-pixel rim (along the silhouette), fraction
//   inner_holes  missing readings in S deeper than that, fraction
//   palm_noise_mm  std of the readings in a disc of half the palm radius about the palm centre
//                after a least-squares plane fit (mm)
//   flying       pixels in the three-pixel ring outside S whose reading lies between the hand and
//                the background (more than 30 mm behind the silhouette's readings within 3 px,
//                more than 30 mm in front of the background: the median of the readings more
//                than 30 mm behind the palm in the ring 6-12 px outside S within 6 px, or of the
//                whole ring where none is that near), fraction of the ring
//   edge_gap     missing readings in that three-pixel ring where the background next to it (the
//                same 6 px) has readings, fraction: the band a sensor leaves empty beside an
//                occluding edge (where the background is out of range, nothing is judged)
//   step_mm      mean step between the distinct readings in that palm disc (mm; the depth's
//                quantisation as the chain sees it)
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "nodes/hand/lack_types.hpp"

namespace hf::eval {

struct DepthStats {
  double rim_holes = 0, inner_holes = 0, palm_noise_mm = 0, flying = 0, step_mm = 0, edge_gap = 0;
};

// One frame; nothing when the palm has no depth or the silhouette is too small to measure.
std::optional<DepthStats> measure_hand_depth(const cv::Mat& depth_mm, const lack::PalmCircle& palm,
                                             double band_mm = 100);

// The median of each statistic over frames.
DepthStats median_stats(const std::vector<DepthStats>& frames);

}  // namespace hf::eval
