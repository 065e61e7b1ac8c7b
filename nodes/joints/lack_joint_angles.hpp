// lack_joint_angles: 3D coordinates and joint angles (Lack 2014, Sec. 3.5, Algorithms 8-10).
// Sec. 3.5.1: every base joint gets the palm's depth, each tip its looked-up depth; points are
// back-projected with the camera intrinsics and taken relative to the palm centre. Algorithms:
//  - 8: theta1 (abduction) is the angle in the x/y plane of the joint -> tip vector, positive
//    towards the thumb; hidden fingers 0. The thesis measures it from the radial direction of the
//    base joint (palm centre -> joint) and adds 35 degrees for the thumb; but a straight finger's
//    radial direction is not its rest direction (the index joint sits towards the thumb, the
//    little one away from it), which gave index -28 and little +25 degrees for a hand spread +7 /
//    -12 (wrong sign, 2-4x the size). Here it is measured in the ground truth's convention
//    (nodes/synth/hand_model.hpp): from each finger's rest direction (`rest_splay_deg`, the thumb's
//    `thumb_rest_deg`) in the hand's frame, whose orientation in the image comes from the
//    visible fingers: mirrored or not from the order their base joints turn around the palm
//    centre against the model's (`base_joint_mm`; a hand seen from the back or from the palm),
//    rotated by the circular mean of their joint -> tip directions against their rest
//    directions (with fewer than two fingers visible, the last frame's). A finger alone cannot
//    tell its abduction from the hand's rotation; the thumb's chord swings with its flexion.
//  - 9: theta2 (base flexion) from the joint -> tip vector in the finger's y/z plane; hidden
//    fingers 85 degrees, the thumb 45.
//  - 10: theta3 (middle) = 0.9 x theta2, hidden 75; theta4 (top) = top_factor x theta3 (the
//    thesis' passive top joint).
// The thesis takes the joint -> tip direction itself as theta2, but that chord tilts more than the
// first phalanx of a curled finger; with `chord_inversion` theta2 is the flexion for which the
// finger model (the phalanx lengths `phalanx_mm`, nodes/joints/finger_model.hpp: by default the
// synthetic hand's; middle 0.9 and top top_factor x middle) has that chord direction. Finally a
// median over the last `median_window` frames (Sec. 3.5.2, reset when the hand is lost). Serial
// (the median keeps state).
//
// Inputs: fingers (NumberedFingers)
// Outputs: angles (HandAngles, for hand_model_render; every frame: while there is no hand the
//   last estimate, at first the open hand, as the simulation holds its pose), estimate
//   (HandPoseEstimate, for JSONL; empty without a hand)
// Parameters: focal_px, cx, cy, thumb_rest_deg, middle_factor, top_factor, chord_inversion,
//   median_window, phalanx_mm, base_joint_mm, rest_splay_deg
//
//   - id: angles
//     type: lack_joint_angles
//     inputs: { fingers: kalman.fingers }
#pragma once

#include <deque>

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"
#include "nodes/joints/finger_model.hpp"

namespace hf::lack {

struct JointAnglesParams {
  double focal_px = 525;
  double cx = 319.5;
  double cy = 239.5;
  double thumb_rest_deg = 39.2;  // the synthetic thumb's rest direction, projected on the palm
  double middle_factor = 0.9;
  double top_factor = 1.0;
  bool chord_inversion = true;
  int median_window = 5;
  std::vector<double> phalanx_mm = default_finger_model().phalanx_mm;          // 3 per finger
  std::vector<double> base_joint_mm = default_finger_model().base_joint_mm;    // 3 per finger
  std::vector<double> rest_splay_deg = default_finger_model().rest_splay_deg;  // 1 per finger
};

// The hand's frame in the image (Algorithm 8's reference): a model direction (x towards the
// thumb, y towards the fingers) maps to the image by a mirror (x -> -x) when `mirrored`, then a
// rotation by `rotation` radians (image axes: x right, y down). `valid` false: not known yet.
struct ImageHandFrame {
  double rotation = 0;
  bool mirrored = false;
  bool valid = false;
  cv::Point2d to_model(cv::Point2f image_direction) const;
};
// The frame from the visible numbered fingers (p's base_joint_mm, rest_splay_deg); `before` when
// fewer than two fingers (thumb not counted) are visible.
ImageHandFrame image_hand_frame(const NumberedFingers& nf, const JointAnglesParams& p,
                                const ImageHandFrame& before);

class JointAngles final : public Node {
 public:
  using Params = JointAnglesParams;
  static NodeSpec spec();
  explicit JointAngles(const Params& p);
  void process(ProcessContext& ctx) override;
  void reset() override {
    history_.clear();
    held_ = hf::synth::open_hand();
    frame_ = {};
  }

 private:
  Params p_;
  ImageHandFrame frame_;  // the last frame's hand frame
  std::deque<hf::synth::HandAngles> history_;
  hf::synth::HandAngles held_ = hf::synth::open_hand();
};

// The median filter of Sec. 3.5: appends `angles` to `history` (at most `window` frames) and
// replaces each joint angle by its median over them.
void median_filter(std::deque<hf::synth::HandAngles>& history, int window,
                   hf::synth::HandAngles& angles);

// Algorithms 8-10 for one frame, before the median (for tests); `last_frame` carries the hand
// frame from frame to frame (see image_hand_frame).
HandPoseEstimate estimate_pose(const NumberedFingers& f, const JointAnglesParams& p);
HandPoseEstimate estimate_pose(const NumberedFingers& f, const JointAnglesParams& p,
                               ImageHandFrame& last_frame);
// The base flexion whose model finger (phalanges `lengths`, middle = m x base, top = t x middle)
// has its joint -> tip chord at `chord_deg` from the palm plane; without `lengths`, the default
// finger model's.
double invert_chord(int finger, double chord_deg, double middle_factor, double top_factor,
                    const std::array<double, 3>& lengths);
double invert_chord(int finger, double chord_deg, double middle_factor, double top_factor);

}  // namespace hf::lack
