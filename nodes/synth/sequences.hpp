// Scripted hand motions: each named sequence is a timeline of hand states, deterministic given
// the seed, with per-repetition variation of timing, hand position, rotation and size ("as five
// test persons would vary"). Every sensor samples the same timeline.
//
// Sequences (visible fingers written as digit sets, 0 = thumb ... 4 = little):
// - occlusion_1..occlusion_4: the thesis' reassignment tests (001_..., Sec. 5.2, Figs. 5.5-5.8):
//   {01234}->{12}->{012}->{0123}->{01234}; {01234}->{4}->{04}->{014}->{0124}->{01234};
//   {01234}->{01}->{014}->{0124}->{01234}; {01234}->{04}->{014}->{01}->{1}->{01234}.
//   The back of the hand faces the camera at ~800 mm (the thesis' desk setup), fingers up; a
//   hidden finger bends fully into the palm and disappears behind it. Each state is reached in
//   0.35-0.7 s and held 0.8-1.3 s.
// - lateral_bend: the bending motion of Table 5.1: the four fingers take the measured real angles
//   (base, middle, top) = (90,84,86), (72,60,70), (65,50,53), (52,40,41), (40,20,25) degrees at
//   steps 1-5 (flexion from straight, see hand_model.hpp), palm towards the camera at ~800 mm.
// - palm_pose: an open hand, palm towards the camera, at 300 mm then 400 mm depth, then at 400 mm
//   rotations to +-30 degrees about the camera's x, y and z axes in turn (the AR paper's Fig. 6).
// - swipe_left/right/up/down: the index finger points at the gesture plane (the laptop screen in
//   the egocentric view, a 300x200 mm plane at 600 mm otherwise), hovers, swipes (0.35-0.55 of the
//   plane in 0.18-0.4 s), then drifts back slowly; one swipe per repetition.
// - gestures: the four swipes in random order per repetition, then some wandering.
// - hover: pointing with tremor and slow relocations, no swipe.
// - wander: random motion that is no swipe (at most 0.22 of the plane per 0.5-1 s).
// - no_hand: background only. distractors: no hand, moving skin-coloured objects.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nodes/synth/hand_model.hpp"

namespace hf::synth {

// Deterministic hashing and random numbers, identical on every platform.
uint64_t mix64(uint64_t x);
uint64_t hash_combine(uint64_t a, uint64_t b);
class Random {
 public:
  explicit Random(uint64_t seed) : state_(mix64(seed + 0x9E3779B97F4A7C15ull)) {}
  uint64_t next() { return state_ = mix64(state_ + 0x9E3779B97F4A7C15ull); }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }
  double gaussian();

 private:
  uint64_t state_;
};

enum class SensorKind { rgbd, stereo, egocentric };

// The sequence names a sensor accepts (the first is its default).
std::vector<std::string> sequence_names(SensorKind sensor);
bool is_pointer_sequence(const std::string& name);

struct SequenceOptions {
  std::string name = "palm_pose";
  int64_t seed = 1;
  int repeat = 1;
  double fps = 30;
  int64_t frames = 0;  // 0 = the timeline's own length; more frames hold the last state
  double hand_scale = 1.0;
  double skin_tone = -1;  // 0 light .. 1 dark; < 0: a random tone per repetition
};

// What a sensor renders at one frame.
struct HandFrame {
  bool present = true;
  HandAngles angles;
  // Non-pointer sequences: the hand pose in the sensor's camera frame.
  HandPose pose;
  // Pointer sequences: where the index fingertip points, in normalised gesture-plane coordinates
  // (0..1, u right, v down), and how far in front of the plane it is (mm); the sensor turns this
  // into a pose.
  bool use_pointer = false;
  cv::Point2d pointer{0.5, 0.5};
  double pointer_depth = 0;
  double roll_deg = 0;  // pointer sequences: wrist rotation about the viewing axis
  double scale = 1;
  double skin_tone = 0.3;
  unsigned scripted_visible = 0x1f;  // bit f: finger f is meant to be visible
  bool holding = false;              // the scripted state is held (not in transition)
  std::string gesture = "none";      // none, hover, wander, swipe_left, ...
  int gesture_index = -1;            // which swipe (0, 1, ...) during a swipe, else -1
  int repetition = 0;
  int moving_distractors = 0;
};

class Sequence {
 public:
  explicit Sequence(const SequenceOptions& opt);
  const SequenceOptions& options() const { return opt_; }
  int64_t frames() const { return frames_; }
  double duration_s() const { return duration_; }
  // The state at `frame` (clamped to the end of the timeline).
  HandFrame at(int64_t frame) const;

 private:
  struct State {
    HandAngles angles;
    cv::Vec3d pos{0, 0, 800};
    cv::Vec3d rot{0, 0, 0};  // degrees about the camera axes, after `base`
    cv::Matx33d base = cv::Matx33d::eye();
    cv::Point2d pointer{0.5, 0.5};
    double pointer_depth = 0;
  };
  struct Segment {
    double t0 = 0, dur = 0;
    State from, to;
    std::string gesture = "none";
    int gesture_index = -1;
    unsigned visible = 0x1f;
    bool holding = false;
    int rep = 0;
  };
  // Appends a segment from the last state to `to`.
  void go(const State& to, double dur, bool holding, const std::string& gesture = "none",
          int gesture_index = -1);
  void hold(double dur, const std::string& gesture = "none") { go(last_, dur, true, gesture); }

  void build_occlusion(const std::vector<unsigned>& states, Random& rng);
  void build_lateral_bend(Random& rng);
  void build_palm_pose(Random& rng);
  void build_pointer(Random& rng);
  void build_empty();

  SequenceOptions opt_;
  bool present_ = true, pointer_ = false;
  int moving_distractors_ = 0;
  std::vector<Segment> segments_;
  std::vector<double> rep_scale_, rep_tone_;
  State last_;
  unsigned last_visible_ = 0x1f;
  int rep_ = 0, swipes_ = 0;
  double duration_ = 0;
  int64_t frames_ = 0;
  uint64_t tremor_seed_ = 0;
};

}  // namespace hf::synth
