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
//   fingertip_error_px.median         true visible fingertips that are reported with their number,
//       held frames of occlusion_1..4 (detection rate reported beside it)
//   palm_error_px.median              palm centre vs. the true 2D palm centre, same frames
//   false_hand_rate.no_hand           frames of no_hand with a palm reported
// The graph runs as written (its writers write under the evaluation's temporary folder).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "nodes/eval/evaluator.hpp"
#include "nodes/hand/lack_types.hpp"
#include "nodes/synth/ground_truth.hpp"

namespace hf::eval {
namespace {

// The every-frame reading's grace for a finger coming into view: the numbering's settle_frames
// (8 by default, during which hide_settling reports it without a number) plus 7 frames for a
// finger growing from the truth's 20 visible pixels to a detected fingertip cluster. 15 frames =
// 0.5 s at 30 fps.
constexpr int kNumberDueFrames = 15;

using lack::NumberedFingers;
using synth::GroundTruth;

struct Frame {
  const GroundTruth* truth = nullptr;
  const NumberedFingers* fingers = nullptr;
  const lack::HandPoseEstimate* estimate = nullptr;
};

std::vector<Frame> frames_of(const Collected& c) {
  std::vector<Frame> out;
  for (const auto& f : c) {
    Frame fr;
    for (const auto& [k, p] : f) {
      if (p.holds<GroundTruth>()) fr.truth = &p.get<GroundTruth>();
      if (p.holds<NumberedFingers>()) fr.fingers = &p.get<NumberedFingers>();
      if (p.holds<lack::HandPoseEstimate>()) fr.estimate = &p.get<lack::HandPoseEstimate>();
    }
    out.push_back(fr);
  }
  return out;
}

// The true visible finger whose tip is nearest `p`, or -1.
int nearest_true_finger(const GroundTruth& t, cv::Point2f p) {
  int best = -1;
  double bd = 1e18;
  for (int k = 0; k < synth::kFingers; ++k) {
    if (!t.fingers[k].visible) continue;
    const double d = cv::norm(cv::Point2d(p) - t.fingers[k].joints2d[3]);
    if (d < bd) bd = d, best = k;
  }
  return best;
}

struct OcclusionStats {
  int repetitions = 0, successes = 0, strict_successes = 0;
  std::vector<double> tip_err, palm_err;
  int tips_true = 0, tips_found = 0;
};

std::string digits(unsigned mask) {
  std::string d;
  for (int k = 0; k < synth::kFingers; ++k)
    if (mask >> k & 1u) d += static_cast<char>('0' + k);
  return d;
}

// One held state [b, e) of one repetition: true when every judged frame is right.
bool judge_state(const std::vector<Frame>& fr, size_t b, size_t e, OcclusionStats& s,
                 std::ostream* out) {
  // Why a state failed, one line per finger: its first wrong frame, or how rarely it was numbered.
  std::ostringstream detail;
  std::ostream* log = out ? &detail : nullptr;
  const size_t from = b + (e - b) / 2;
  const unsigned shown = fr[b].truth->scripted_visible;
  std::array<int, synth::kFingers> right{};
  std::array<bool, synth::kFingers> told{};
  bool ok = true;
  for (size_t i = from; i < e; ++i) {
    const GroundTruth& t = *fr[i].truth;
    const NumberedFingers* nf = fr[i].fingers;
    if (nf) s.palm_err.push_back(cv::norm(cv::Point2d(nf->palm.center) - t.palm_center2d));
    for (int k = 0; k < synth::kFingers; ++k) {
      if (t.fingers[k].visible) ++s.tips_true;
      if (!nf || !nf->finger[k].visible) continue;
      const int j = nearest_true_finger(t, nf->finger[k].tip);
      if (j != k) {
        if (!told[k] && log) {
          *log << "    frame " << i << ": number " << k << " is on ";
          if (j < 0)
            *log << "no visible finger";
          else
            *log << "true finger " << j << " (tip " << nf->finger[k].tip << ", true "
                 << t.fingers[j].joints2d[3] << ", own " << t.fingers[k].joints2d[3] << ")";
          *log << "\n";
        }
        told[k] = true;
        ok = false;
        continue;
      }
      ++right[k];
      ++s.tips_found;
      s.tip_err.push_back(cv::norm(cv::Point2d(nf->finger[k].tip) - t.fingers[k].joints2d[3]));
    }
  }
  for (int k = 0; k < synth::kFingers; ++k)
    if ((shown >> k & 1u) && 2 * right[k] < static_cast<int>(e - from)) {
      if (log)
        *log << "    finger " << k << " carries its number in " << right[k] << " of " << e - from
             << " judged frames\n";
      ok = false;
    }
  if (!ok && out)
    *out << "  repetition " << fr[b].truth->repetition << " state {" << digits(shown)
         << "} (held frames " << b << "-" << e << ", judged from " << from << "):\n"
         << detail.str();
  return ok;
}

// The stricter reading ("if a single finger is falsely assigned during the procedure, the test
// is declared as having failed"): no reported finger carries a wrong number in any frame with a
// hand, transitions and the first half of each state included. Reported beside the protocol.
// "No number" is no wrong number, but it is not right either once the finger has had time to
// settle: a true finger visible (and shown by the script) for more than `due` frames in a row that
// is not reported with its number fails the repetition too.
std::map<int, bool> judge_every_frame(const std::vector<Frame>& fr, int due) {
  std::map<int, bool> ok;
  std::array<int, synth::kFingers> run{};  // frames each true finger has been visible in a row
  int rep = -1;
  for (const Frame& f : fr) {
    if (!f.truth || !f.truth->hand_present) {
      run = {};
      continue;
    }
    if (f.truth->repetition != rep) run = {}, rep = f.truth->repetition;
    auto [it, fresh] = ok.try_emplace(f.truth->repetition, true);
    std::array<bool, synth::kFingers> numbered{};
    if (f.fingers)
      for (int k = 0; k < synth::kFingers; ++k)
        if (f.fingers->finger[k].visible) {
          const int j = nearest_true_finger(*f.truth, f.fingers->finger[k].tip);
          if (j != k)
            it->second = false;
          else
            numbered[k] = true;
        }
    for (int k = 0; k < synth::kFingers; ++k) {
      // visible in the image and meant to be shown by the script (a finger folded behind the
      // palm can keep 20 visible pixels of knuckle that no detector calls a finger)
      const bool shown = f.truth->fingers[k].visible && (f.truth->scripted_visible >> k & 1u);
      run[k] = shown ? run[k] + 1 : 0;
      if (run[k] > due && !numbered[k]) it->second = false;
    }
  }
  return ok;
}

void judge_occlusion(const std::vector<Frame>& fr, OcclusionStats& s, std::ostream* log) {
  std::map<int, bool> rep_ok;
  size_t i = 0;
  while (i < fr.size()) {
    if (!fr[i].truth || !fr[i].truth->holding || !fr[i].truth->hand_present) {
      ++i;
      continue;
    }
    size_t e = i;
    while (e < fr.size() && fr[e].truth && fr[e].truth->holding &&
           fr[e].truth->repetition == fr[i].truth->repetition &&
           fr[e].truth->scripted_visible == fr[i].truth->scripted_visible)
      ++e;
    const bool ok = judge_state(fr, i, e, s, log);
    auto [it, fresh] = rep_ok.try_emplace(fr[i].truth->repetition, true);
    it->second = it->second && ok;
    i = e;
  }
  s.repetitions = static_cast<int>(rep_ok.size());
  for (const auto& [r, ok] : rep_ok) s.successes += ok;
  const std::map<int, bool> strict = judge_every_frame(fr, kNumberDueFrames);
  for (const auto& [r, ok] : rep_ok) s.strict_successes += ok && strict.count(r) && strict.at(r);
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
                    {"camera.truth", "kalman.fingers"});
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
  }
  m["fingertip_error_px.median"] = {median(all.tip_err), "<= 3",
                                    std::to_string(all.tip_err.size()) + " tips"};
  m["fingertip_detection_rate"] = {
      all.tips_true ? static_cast<double>(all.tips_found) / all.tips_true : 0.0, "",
      "true visible tips reported with their number, judged frames"};
  m["palm_error_px.median"] = {median(all.palm_err), "<= 4",
                               std::to_string(all.palm_err.size()) + " frames"};

  if (log) *log << "lack2014: lateral_bend\n";
  {
    const Collected c = run_collect(opts, {"camera.sequence=lateral_bend"},
                                    {"camera.truth", "angles.estimate"}, opts.quick ? 200 : -1);
    std::array<std::vector<double>, 3> err;
    int frames = 0, estimated = 0;
    for (const Frame& f : frames_of(c)) {
      if (!f.truth || !f.truth->holding || !f.truth->hand_present) continue;
      ++frames;
      estimated += f.estimate != nullptr;
      for (int k = 1; k < synth::kFingers; ++k) {
        const synth::FingerAngles& t = f.truth->angles.finger[k];
        const synth::FingerAngles e =
            f.estimate ? f.estimate->angles.finger[k] : synth::FingerAngles{0, 85, 75, 75};
        err[0].push_back(std::abs(e.base - t.base));
        err[1].push_back(std::abs(e.middle - t.middle));
        err[2].push_back(std::abs(e.top - t.top));
      }
    }
    const auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? std::nan("") : s / v.size();
    };
    const std::string note =
        std::to_string(frames) + " held frames, " + std::to_string(estimated) + " estimated";
    m["angle_mae_deg.base"] = {mean(err[0]), "<= 4", note + "; thesis: 2-20"};
    m["angle_mae_deg.middle"] = {mean(err[1]), "<= 4", "thesis: 0-25"};
    m["angle_mae_deg.top"] = {mean(err[2]), "<= 8", "thesis: 1-50"};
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
