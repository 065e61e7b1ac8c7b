// The Lack 2014 evaluation's scoring (nodes/eval/lack2014_eval.cpp) on collected frames: the
// thesis' Sec. 5.2 finger-numbering protocol per repetition (judged frames: the second half of
// every held state), its stricter every-frame reading, fingertip and palm errors, and the
// lateral_bend angle errors. Apart from the runs so that it can be tested on hand-made frames.
#pragma once

#include <array>
#include <iosfwd>
#include <map>
#include <vector>

#include "nodes/eval/evaluator.hpp"
#include "nodes/hand/lack_types.hpp"
#include "nodes/synth/ground_truth.hpp"

namespace hf::eval::lack2014 {

// The every-frame reading's grace for a finger coming into view: the numbering's settle_frames
// (8 by default, during which hide_settling reports it without a number) plus 7 frames for a
// finger growing from the truth's 20 visible pixels to a detected fingertip cluster. 15 frames =
// 0.5 s at 30 fps.
inline constexpr int kNumberDueFrames = 15;

// One collected frame: whichever packets of these types it holds.
struct Frame {
  const synth::GroundTruth* truth = nullptr;
  const lack::NumberedFingers* fingers = nullptr;
  const lack::HandPoseEstimate* estimate = nullptr;
};
std::vector<Frame> frames_of(const Collected& c);

// The true visible finger whose tip is nearest `p`, or -1.
int nearest_true_finger(const synth::GroundTruth& t, cv::Point2f p);

struct OcclusionStats {
  int repetitions = 0, successes = 0, strict_successes = 0;
  std::vector<double> tip_err, palm_err;
  int tips_true = 0, tips_found = 0;
  // |estimated - true| abduction of each true visible finger (0 = thumb) whose estimate carries
  // its number, in judged frames with an estimate (angles.estimate collected).
  std::array<std::vector<double>, synth::kFingers> abduction_err;
};

// One held state [b, e) of one repetition: true when every judged frame (the second half) is
// right: no reported finger's tip nearest another true finger, and every finger the script shows
// reported with its number in at least half of them. Adds tip, palm and abduction errors to `s`;
// why it failed goes to `out`.
bool judge_state(const std::vector<Frame>& fr, size_t b, size_t e, OcclusionStats& s,
                 std::ostream* out);

// The stricter reading per repetition: no wrong number in any frame with a hand, and no true
// finger shown (visible and scripted) for more than `due` frames in a row without its number.
std::map<int, bool> judge_every_frame(const std::vector<Frame>& fr, int due);

// The protocol over a whole sequence: its held states judged, repetitions counted.
void judge_occlusion(const std::vector<Frame>& fr, OcclusionStats& s, std::ostream* log);

// lateral_bend: |estimate - truth| of fingers 1-4's base, middle, top flexion over the held
// frames with a hand; a frame without an estimate counts the thesis' hidden-finger angles
// (85/75/75) as the estimate.
struct AngleErrors {
  std::array<std::vector<double>, 3> err;
  int frames = 0, estimated = 0;
};
AngleErrors angle_errors(const std::vector<Frame>& fr);

// The lateral_bend scene seeds: tuning 1-5 (parameters are chosen on these), held out 6-10 (only
// reported); quick: the first of each.
std::vector<int> lateral_bend_seeds(bool held_out, bool quick);

}  // namespace hf::eval::lack2014
