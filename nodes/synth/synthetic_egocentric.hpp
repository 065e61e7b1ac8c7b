// synthetic_egocentric: an 800x600 head-mounted camera (f = 560 px, mild barrel distortion, small
// head motion) looking down at a desk with a laptop: a bright display (a desktop with windows)
// inside a dark bezel, wood, a mug, a book; a right hand points its index finger at the display
// from the bottom right. The input of the egocentric system (002_...: screen corners by Canny,
// Hough and Harris, the index fingertip inside the screen region, swipes left/right/up/down).
// The default motion blur (half the frame time) smears fast swipes as a small camera does.
//
// Sequences (nodes/synth/sequences.hpp): swipe_left, swipe_right, swipe_up, swipe_down (one swipe
// per repetition: 0.35-0.55 of the display width in 0.18-0.4 s, then a slow return), gestures (the
// four in random order, then wandering), hover (pointing, no swipe), wander (random motion that is
// no swipe), no_hand, distractors (skin-coloured objects, no hand).
//
// Outputs: frame (Mat 8UC3 BGR), mask (Mat 8UC1, 255 = hand), truth (GroundTruth with the four
//   display corners, the bezel corners and the gesture label)
// Parameters: sequence, seed, repeat, frames, fps, clutter, hand_scale, skin_tone, forearm,
//   color_noise, motion_blur, distortion (scales k1 = -0.08, k2 = 0.012), head_motion (scales the
//   head's +-1 degree sway; 0 = still)
//
//   - id: glasses
//     type: synthetic_egocentric
//     params: { sequence: gestures, repeat: 3 }
#pragma once

#include <memory>

#include "core/mat.hpp"
#include "nodes/synth/sensors.hpp"

namespace hf::synth {

class SyntheticEgocentric final : public Node {
 public:
  using Params = EgocentricConfig;
  static NodeSpec spec();
  explicit SyntheticEgocentric(const Params& p);
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override { next_ = 0; }
  int64_t expected_frames() const override { return frames_; }

 private:
  Params p_;
  int64_t frames_ = 0, next_ = 0;
  std::unique_ptr<EgocentricSensor> sensor_;
};

}  // namespace hf::synth
