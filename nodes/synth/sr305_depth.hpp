// The depth of an Intel SR305 (coded light, 0.125 mm units) as the Lack chain sees it on the real
// recordings in $HANDFLOW_DATA/hands/depth-sr305/, for `synthetic_rgbd`'s `depth_noise: sr305`
// preset: no disparity steps (the SR305's readings are dense in 0.125 mm; the chain rounds them to
// whole mm), noise on flat surfaces of `noise_mm` at 600 mm growing with the square of the
// distance, a band of missing readings along occluding edges (`edge_px` wide, each pixel lost with
// `edge_drop`), mixed readings between the two sides of an edge (`flying`; the real frames show
// none: the SR305 filters them), the filter's empty band on the far side of an occluding edge
// (`far_edge_px`, `far_drop`: on the real frames most readings 1-3 px outside the hand's
// silhouette are missing even where the background beyond is in range, the `edge_gap` statistic),
// small clusters of missing readings on surfaces (`hole_rate`),
// the projector's shadow and the Kinect model's near limit, and the SR305's range of 1.5 m
// (`max_mm`; further readings are missing, as on the real frames). The defaults were set so that
// nodes/eval/depth_stats.hpp measures the same on synthetic occlusion_1 as on the 19 real frames
// (`handflow eval graphs/lack2014_hand_pose.sr305.yaml` prints both sides). Against the Kinect
// model the SR305 has fewer holes along the silhouette (4 % of the rim against 9 %), no disparity
// steps, and slightly more noise on the palm.
#pragma once

#include <opencv2/core.hpp>

#include "nodes/synth/raster.hpp"
#include "nodes/synth/scene.hpp"

namespace hf::synth {

struct Sr305Model {
  double noise_mm = 1.2;  // sigma at 600 mm, white per pixel
  int edge_px = 1;        // the band of lost readings reaches this far from an occluding edge
  double edge_drop = 0.06;
  double flying = 0.0;  // of the pixels next to an occluding edge (the far side)
  // The SR305's own filtering: readings on the far side of an occluding edge, within `far_edge_px`
  // of the nearer surface, are invalidated (each with `far_drop`), so that no mixed return is
  // left between hand and background.
  double max_mm = 1500;  // the SR305's range (the recordings' readme: 150 cm at most)
  int far_edge_px = 3;
  double far_drop = 0.7;
  double hole_rate = 0.0008;  // seeds of 2x2 clusters of lost readings, per pixel
  double jump_mm = 25;        // an occluding edge: a depth step at least this (or 3 % of depth)
};

cv::Mat sr305_depth(const Buffers& buf, const DepthModel& range, const Sr305Model& model,
                    const NoiseTable& noise, uint64_t frame_key);

}  // namespace hf::synth
