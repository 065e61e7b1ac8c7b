// motion_mask: where the image changed, for picking the moving hand out of a skin-coloured
// background on video (EgoGestAR's curtains and corridors share the skin's chroma; the hand is
// what moves). A serial node keeping the grey frames (blurred by blur_px, a Gaussian) of the last
// frame_gap frames: a pixel moves when |grey(t) - grey(t - frame_gap)| > diff_thr; an opening
// (open_px) drops isolated pixels, and the moving pixels are dilated by dilate_px (an ellipse) so
// that the inside of a hand whose edges moved is covered too. With compensate, the older frame is
// first warped onto the current one by the homography of the camera's own motion (corners of
// the older frame tracked by pyramidal Lucas-Kanade, RANSAC; a head-worn camera turns, and the
// edges of a textured background all move otherwise); no homography = no warp. The first
// frame_gap frames (no frame that old yet) give an all-zero mask. With match_gain the older frame
// is scaled to the current one's mean brightness (a camera's automatic exposure). With
// edge_tolerance_px > 0 the difference is edge-tolerant: a residual misregistration of the warped
// older frame by d px leaves a difference of about d * |gradient| along strong still edges (a
// window frame, a door), while a moving hand differs far more than its local gradient; a pixel
// then moves when the difference exceeds diff_thr + edge_tolerance_px * min(|grad grey(t)|,
// |grad warped|) (Sobel magnitude of the blurred frames, grey levels per pixel; the smaller of
// the two, as a still edge is strong in both frames and a moved one in only one). 0 = off. On
// EgoGestAR it also removes the small sideways jitter of a finger's sides that a vertical stroke
// is seen by; graphs/egocentric_swipe_real_video.yaml uses 0.45 together with tip_tracker, which
// carries the fingertip through the frames so lost. A reset clears
// the history.
//
// Inputs: image (Mat 8UC3 BGR or 8UC1)   Outputs: mask (Mat 8UC1, 255 = moving)
// Parameters: frame_gap, diff_thr, blur_px, open_px, dilate_px, compensate, match_gain,
//             edge_tolerance_px
//
//   - id: motion
//     type: motion_mask
//     inputs: { image: camera.image }
//     params: { frame_gap: 3, diff_thr: 15, dilate_px: 25, compensate: true, match_gain: true }
#pragma once

#include <deque>
#include <opencv2/core.hpp>

#include "core/node.hpp"

namespace hf::nodes {

struct MotionMaskParams {
  int frame_gap = 3;
  int diff_thr = 15;
  int blur_px = 5;
  int open_px = 3;
  int dilate_px = 25;
  bool compensate = true;
  bool match_gain = false;
  double edge_tolerance_px = 0;
};

class MotionMask final : public Node {
 public:
  using Params = MotionMaskParams;
  static NodeSpec spec();
  explicit MotionMask(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override { history_.clear(); }

 private:
  Params p_;
  std::deque<cv::Mat> history_;
};

}  // namespace hf::nodes
