// lack_joint_angles: 3D coordinates and joint angles (Lack 2014, Sec. 3.5, Algorithms 8-10).
// Sec. 3.5.1: every base joint gets the palm's depth, each tip its looked-up depth; points are
// back-projected with the camera intrinsics and taken relative to the palm centre. Algorithms:
//  - 8: theta1 (abduction) is the angle in the x/y plane between the radial direction of the base
//    joint and the joint -> tip vector, positive towards the thumb; the thumb adds 35 degrees;
//    hidden fingers 0.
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
// Parameters: focal_px, cx, cy, thumb_offset_deg, middle_factor, top_factor, chord_inversion,
//   median_window, phalanx_mm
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
  double thumb_offset_deg = 35;
  double middle_factor = 0.9;
  double top_factor = 1.0;
  bool chord_inversion = true;
  int median_window = 5;
  std::vector<double> phalanx_mm = default_finger_model().phalanx_mm;  // 3 per finger
};

class JointAngles final : public Node {
 public:
  using Params = JointAnglesParams;
  static NodeSpec spec();
  explicit JointAngles(const Params& p) : p_(p) { phalanx_lengths(p_.phalanx_mm, 0); }
  void process(ProcessContext& ctx) override;
  void reset() override {
    history_.clear();
    held_ = hf::synth::open_hand();
  }

 private:
  Params p_;
  std::deque<hf::synth::HandAngles> history_;
  hf::synth::HandAngles held_ = hf::synth::open_hand();
};

// The median filter of Sec. 3.5: appends `angles` to `history` (at most `window` frames) and
// replaces each joint angle by its median over them.
void median_filter(std::deque<hf::synth::HandAngles>& history, int window,
                   hf::synth::HandAngles& angles);

// Algorithms 8-10 for one frame, before the median (for tests).
HandPoseEstimate estimate_pose(const NumberedFingers& f, const JointAnglesParams& p);
// The base flexion whose model finger (phalanges `lengths`, middle = m x base, top = t x middle)
// has its joint -> tip chord at `chord_deg` from the palm plane; without `lengths`, the default
// finger model's.
double invert_chord(int finger, double chord_deg, double middle_factor, double top_factor,
                    const std::array<double, 3>& lengths);
double invert_chord(int finger, double chord_deg, double middle_factor, double top_factor);

}  // namespace hf::lack
