// `handflow eval graphs/lack2014_hand_pose.yaml`: the Lack 2014 system (001_..., chapter 5)
// measured on synthetic_rgbd with ground truth.
//
// Metrics:
//   finger_id_success.occlusion_1..4  the thesis' Sec. 5.2 protocol per repetition (30 varied
//       repetitions each; quick: 2): a repetition fails when, in a judged frame, a reported finger
//       carries a wrong number (its tip is nearest another true finger's tip), or when a finger the
//       script shows is reported with its number in less than half of a state's judged frames.
//       Judged frames: the second half of every held state (the thesis rates the state after each
//       transition, "until full recovery"); transitions are not judged. The progress log names,
//       per failed state of a repetition, each finger's first wrong frame (which number landed on
//       which true finger) or how rarely it carried its number.
//   finger_id_success_every_frame.occlusion_1..4  (no target) the stricter reading beside it: a
//       repetition also fails on a wrong number in any frame with a hand, transitions and the first
//       half of each state included, or when a true finger visible and shown by the script for
//       more than 15 frames in a row (kNumberDueFrames: the settling window plus the detection of
//       an emerging finger) is reported without its number ("no number" is not counted as right
//       once it is due).
//   angle_mae_deg.base/.middle/.top   lateral_bend (Sec. 5.1, Table 5.1): mean |estimate - truth|
//       of the four fingers' flexion angles over the held frames of all five steps; a frame
//       without an estimate counts the thesis' hidden-finger angles (85/75/75) as the estimate.
//       Over the tuning seeds 1-5 (the flexion parameters were chosen on those); `.heldout`: the
//       same over seeds 6-10, which no parameter choice looks at (quick: seeds 1 and 6).
//   fingertip_error_px.median         true visible fingertips that are reported with their number,
//       held frames of occlusion_1..4 (detection rate reported beside it)
//   palm_error_px.median              palm centre vs. the true 2D palm centre, same frames
//   angle_mae_deg.abduction           |estimate - truth| of the abduction (theta1, the ground
//       truth's convention: from each finger's rest direction, positive towards the thumb) of
//       every true visible finger reported with its number, all five, same frames
//   false_hand_rate.no_hand           frames of no_hand with a palm reported
// The graph runs as written (its writers write under the evaluation's temporary folder).
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "nodes/eval/evaluator.hpp"
#include "nodes/eval/lack2014_metrics.hpp"
#include "nodes/hand/lack_types.hpp"
#include "nodes/synth/ground_truth.hpp"

namespace hf::eval {
namespace {

using lack2014::Frame;
using lack2014::frames_of;
using lack2014::judge_occlusion;
using lack2014::OcclusionStats;

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

Metrics lack2014_evaluate(const EvalOptions& opts) {
  std::ostream* log = opts.log;
  Metrics m;
  const int reps = opts.quick ? 2 : 30;
  const char* thesis[4] = {"0.70", "0.70", "0.48", "0.62"};
  OcclusionStats all;
  for (int k = 1; k <= 4; ++k) {
    const std::string seq = "occlusion_" + std::to_string(k);
    if (log) *log << "lack2014: " << seq << " x" << reps << "\n";
    const Collected c =
        run_collect(opts,
                    {"camera.sequence=" + seq, "camera.repeat=" + std::to_string(reps),
                     "camera.seed=" + std::to_string(100 + k)},
                    {"camera.truth", "kalman.fingers", "angles.estimate"});
    OcclusionStats s;
    judge_occlusion(frames_of(c), s, log);
    m["finger_id_success." + seq] = {
        s.repetitions ? static_cast<double>(s.successes) / s.repetitions : 0.0, ">= 0.95",
        std::to_string(s.successes) + "/" + std::to_string(s.repetitions) +
            " repetitions; thesis: " + thesis[k - 1]};
    m["finger_id_success_every_frame." + seq] = {
        s.repetitions ? static_cast<double>(s.strict_successes) / s.repetitions : 0.0, "",
        "no wrong number in any frame, transitions included"};
    all.tip_err.insert(all.tip_err.end(), s.tip_err.begin(), s.tip_err.end());
    all.palm_err.insert(all.palm_err.end(), s.palm_err.begin(), s.palm_err.end());
    all.tips_true += s.tips_true;
    all.tips_found += s.tips_found;
    for (int f = 0; f < synth::kFingers; ++f)
      all.abduction_err[f].insert(all.abduction_err[f].end(), s.abduction_err[f].begin(),
                                  s.abduction_err[f].end());
  }
  {
    std::vector<double> pooled;
    std::ostringstream per;
    for (int f = 0; f < synth::kFingers; ++f) {
      pooled.insert(pooled.end(), all.abduction_err[f].begin(), all.abduction_err[f].end());
      per << (f ? ", " : "") << synth::kFingerNames[f] << " " << std::fixed << std::setprecision(1)
          << mean_of(all.abduction_err[f]);
    }
    m["angle_mae_deg.abduction"] = {
        mean_of(pooled), "<= 6",
        std::to_string(pooled.size()) + " numbered visible fingers of " +
            std::to_string(all.tips_true) + " true, judged frames of occlusion_1..4; " + per.str()};
  }
  m["fingertip_error_px.median"] = {median(all.tip_err), "<= 3",
                                    std::to_string(all.tip_err.size()) + " tips"};
  m["fingertip_detection_rate"] = {
      all.tips_true ? static_cast<double>(all.tips_found) / all.tips_true : 0.0, "",
      "true visible tips reported with their number, judged frames"};
  m["palm_error_px.median"] = {median(all.palm_err), "<= 4",
                               std::to_string(all.palm_err.size()) + " frames"};

  // lateral_bend: parameters are chosen on the tuning seeds; the held-out seeds only report.
  for (const bool held_out : {false, true}) {
    lack2014::AngleErrors ae;
    const std::vector<int> seeds = lack2014::lateral_bend_seeds(held_out, opts.quick);
    std::string list;
    for (int seed : seeds) {
      if (log) *log << "lack2014: lateral_bend seed " << seed << "\n";
      const Collected c =
          run_collect(opts, {"camera.sequence=lateral_bend", "camera.seed=" + std::to_string(seed)},
                      {"camera.truth", "angles.estimate"}, opts.quick ? 200 : -1);
      const lack2014::AngleErrors one = lack2014::angle_errors(frames_of(c));
      for (int k = 0; k < 3; ++k)
        ae.err[k].insert(ae.err[k].end(), one.err[k].begin(), one.err[k].end());
      ae.frames += one.frames;
      ae.estimated += one.estimated;
      list += (list.empty() ? "" : ",") + std::to_string(seed);
    }
    const std::string sfx = held_out ? ".heldout" : "";
    const std::string note = std::string(held_out ? "held-out" : "tuning") + " seeds " + list +
                             ", " + std::to_string(ae.frames) + " held frames, " +
                             std::to_string(ae.estimated) + " estimated";
    m["angle_mae_deg.base" + sfx] = {mean_of(ae.err[0]), "<= 4", note + "; thesis: 2-20"};
    m["angle_mae_deg.middle" + sfx] = {mean_of(ae.err[1]), "<= 4", "thesis: 0-25"};
    m["angle_mae_deg.top" + sfx] = {mean_of(ae.err[2]), "<= 8", "thesis: 1-50"};
  }

  if (log) *log << "lack2014: no_hand\n";
  {
    const Collected c =
        run_collect(opts, {"camera.sequence=no_hand"}, {"kalman.fingers"}, opts.quick ? 60 : -1);
    int hands = 0;
    for (const Frame& f : frames_of(c)) hands += f.fingers != nullptr;
    m["false_hand_rate.no_hand"] = {c.empty() ? 0.0 : static_cast<double>(hands) / c.size(), "== 0",
                                    std::to_string(c.size()) + " frames"};
  }
  return m;
}

}  // namespace

HF_REGISTER_EVALUATOR("lack2014_hand_pose",
                      "Lack 2014 hand pose: finger numbering after occlusion (Sec. 5.2), lateral "
                      "bend angles (Sec. 5.1), fingertip and palm error, false hands on no_hand",
                      lack2014_evaluate)

}  // namespace hf::eval
