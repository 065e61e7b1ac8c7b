#include "nodes/eval/lack2014_metrics.hpp"

#include <cmath>
#include <ostream>
#include <sstream>
#include <string>

namespace hf::eval::lack2014 {

using lack::NumberedFingers;
using synth::GroundTruth;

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

namespace {

std::string digits(unsigned mask) {
  std::string d;
  for (int k = 0; k < synth::kFingers; ++k)
    if (mask >> k & 1u) d += static_cast<char>('0' + k);
  return d;
}

}  // namespace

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
      if (const lack::HandPoseEstimate* est = fr[i].estimate;
          est && est->finger[k].visible && nearest_true_finger(t, est->finger[k].tip) == k)
        s.abduction_err[k].push_back(
            std::abs(est->angles.finger[k].abduction - t.angles.finger[k].abduction));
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

AngleErrors angle_errors(const std::vector<Frame>& fr) {
  AngleErrors a;
  auto& err = a.err;
  for (const Frame& f : fr) {
    if (!f.truth || !f.truth->holding || !f.truth->hand_present) continue;
    ++a.frames;
    a.estimated += f.estimate != nullptr;
    for (int k = 1; k < synth::kFingers; ++k) {
      const synth::FingerAngles& t = f.truth->angles.finger[k];
      const synth::FingerAngles e =
          f.estimate ? f.estimate->angles.finger[k] : synth::FingerAngles{0, 85, 75, 75};
      err[0].push_back(std::abs(e.base - t.base));
      err[1].push_back(std::abs(e.middle - t.middle));
      err[2].push_back(std::abs(e.top - t.top));
    }
  }
  return a;
}

std::vector<int> lateral_bend_seeds(bool held_out, bool quick) {
  const int first = held_out ? 6 : 1;
  std::vector<int> s;
  for (int k = 0; k < (quick ? 1 : 5); ++k) s.push_back(first + k);
  return s;
}

}  // namespace hf::eval::lack2014
