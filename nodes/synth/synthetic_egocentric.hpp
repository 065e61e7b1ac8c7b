// synthetic_egocentric: an 800x600 head-mounted camera (f = 560 px, mild barrel distortion, small
// head motion) looking at a desk whose displays are as hard as the real ESP32 screen frames
// (data/esp32-cam/screen-frames): the primary display (`display`: a laptop, a desk monitor or a
// TV across the room) shows a dark or a bright wallpaper, a menu bar, light and dark-mode windows
// with title bars and text (some reaching the display's edge), a photo or video window, a glare
// spot and soft reflections, inside a thin black bezel (laptop: 0.5-1 % of the display width, with
// a notch and a rounded aluminium lid above its keyboard; TV: up to 3 %). Around it: a second
// monitor or TV with a bright photo (cut by the image border or wholly in view), picture frames
// and a smart display, a window, a keypad, a phone, cables, a book, a mug. Exposure and white
// balance vary per seed and drift slowly per frame. A right hand points its index finger at the
// display from the bottom right (at arm's length in front of a monitor or TV). The input of the
// egocentric system (002_...: screen corners by Canny, Hough and Harris, the index fingertip
// inside the screen region, swipes left/right/up/down). The default motion blur (half the frame
// time) smears fast swipes as a small camera does.
//
// Sequences (nodes/synth/sequences.hpp): swipe_left, swipe_right, swipe_up, swipe_down (one swipe
// per repetition: 0.35-0.55 of the display width in 0.18-0.4 s, then a slow return), gestures (the
// four in random order, then wandering), hover (pointing, no swipe), wander (random motion that is
// no swipe), no_hand, distractors (skin-coloured objects, no hand).
//
// Outputs: frame (Mat 8UC3 BGR), mask (Mat 8UC1, 255 = hand), truth (GroundTruth with the primary
//   display's lit-area corners and bezel corners, `screen_visible` (false for display: none),
//   the display style and the gesture label)
// Parameters: sequence, seed, repeat, frames, fps, clutter, hand_scale, skin_tone, forearm,
//   color_noise, motion_blur, distortion (scales k1 = -0.08, k2 = 0.012), head_motion (scales the
//   head's +-1 degree sway; 0 = still), display (laptop, monitor, tv, random, none), wallpaper
//   (random, dark, bright)
//
//   - id: glasses
//     type: synthetic_egocentric
//     params: { sequence: gestures, repeat: 3, display: laptop }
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
