// synthetic_rgbd: a Kinect-like colour + registered depth camera (640x480, f = 525 px, 30 fps)
// looking at a posable hand (nodes/synth/hand_model.hpp) in front of a user at a desk, the setup
// of the thesis (001_..., Sec. 4, Sec. 5.2: Kinect ~80 cm from the user). Colour, depth, mask and
// ground truth come from one z-buffer. Depth: millimetres, 0 = no reading; noise growing with the
// square of the distance (Kinect v1 model), 1/8-pixel disparity quantisation, no readings in the IR
// projector's shadow, on occluding edges and grazing surfaces, and outside [min_range, max_range],
// so the thesis' flood-fill and dilate/erode repairs (Sec. 3.2, 3.3) have work to do.
//
// Sequences (`sequence`), see nodes/synth/sequences.hpp: occlusion_1..occlusion_4 (Figs. 5.5-5.8,
// back of the hand to the camera, hidden fingers bent into the palm), lateral_bend (Table 5.1
// angles), palm_pose (AR paper Fig. 6: 300/400 mm, +-30 degree rotations), swipe_left/right/up/
// down, gestures, hover, wander (pointing at a plane 600 mm away), no_hand, distractors.
//
// Outputs: color (Mat 8UC3 BGR), depth (Mat 16UC1 mm), mask (Mat 8UC1, 255 = hand and forearm),
//   truth (GroundTruth)
// Parameters: sequence, seed, repeat, frames, fps, clutter, hand_scale, skin_tone, forearm,
//   color_noise, motion_blur, user (the person behind the hand), depth_noise (kinect | sr305: the
//   real SR305 frames' depth, nodes/synth/sr305_depth.hpp), depth_noise_scale, min_range_mm,
//   max_range_mm
//
//   - id: kinect
//     type: synthetic_rgbd
//     params: { sequence: occlusion_1, repeat: 5, seed: 3 }
#pragma once

#include <memory>

#include "core/mat.hpp"
#include "nodes/synth/sensors.hpp"

namespace hf::synth {

class SyntheticRgbd final : public Node {
 public:
  using Params = RgbdConfig;
  static NodeSpec spec();
  explicit SyntheticRgbd(const Params& p);
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override { next_ = 0; }
  int64_t expected_frames() const override { return frames_; }

 private:
  Params p_;
  int64_t frames_ = 0, next_ = 0;
  std::unique_ptr<RgbdSensor> sensor_;
};

}  // namespace hf::synth
