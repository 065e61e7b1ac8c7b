// The Lack 2014 evaluation's scoring (nodes/eval/lack2014_metrics.hpp) on hand-made frames
// whose verdicts are known: numbering right, wrong in a judged frame or only in a transition,
// a shown finger reported too rarely, tip/palm errors of chosen offsets, angle errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "nodes/eval/lack2014_metrics.hpp"

namespace hf::eval::lack2014 {
namespace {

using lack::NumberedFingers;
using synth::GroundTruth;

// True tips 40 px apart along x, palm centre at (100, 200); all five fingers visible and shown.
GroundTruth truth(int repetition, bool holding = true) {
  GroundTruth g;
  g.hand_present = true;
  g.holding = holding;
  g.repetition = repetition;
  g.scripted_visible = 0x1f;
  g.palm_center2d = {100, 200};
  for (int k = 0; k < synth::kFingers; ++k) {
    g.fingers[k].visible = true;
    g.fingers[k].joints2d[3] = {20.0 + 40 * k, 100};
  }
  return g;
}

// Every finger reported at its true tip shifted by (1, 0) (tip error 1 px), palm 2 px off.
NumberedFingers right_numbers(const GroundTruth& g) {
  NumberedFingers nf;
  nf.initialised = true;
  nf.palm.center = cv::Point2f(g.palm_center2d) + cv::Point2f(0, 2);
  for (int k = 0; k < synth::kFingers; ++k) {
    nf.finger[k].visible = true;
    nf.finger[k].tip = cv::Point2f(g.fingers[k].joints2d[3]) + cv::Point2f(1, 0);
  }
  return nf;
}

// Frames of the packets as run_collect would give them.
struct Sequence {
  std::vector<GroundTruth> truths;
  std::vector<std::optional<NumberedFingers>> fingers;
  Collected collected() const {
    Collected c;
    for (size_t i = 0; i < truths.size(); ++i) {
      c.emplace_back();
      c.back()["camera.truth"] = Packet::make(truths[i], Timestamp{});
      if (fingers[i]) c.back()["kalman.fingers"] = Packet::make(*fingers[i], Timestamp{});
    }
    return c;
  }
  void add(const GroundTruth& g, std::optional<NumberedFingers> nf) {
    truths.push_back(g);
    fingers.push_back(std::move(nf));
  }
};

TEST(Lack2014Metrics, NearestTrueFingerSkipsHiddenOnes) {
  GroundTruth g = truth(0);
  EXPECT_EQ(nearest_true_finger(g, {62, 100}), 1);
  g.fingers[1].visible = false;
  EXPECT_EQ(nearest_true_finger(g, {62, 100}), 2);  // 100 is nearer than 20
  for (auto& f : g.fingers) f.visible = false;
  EXPECT_EQ(nearest_true_finger(g, {62, 100}), -1);
}

// Repetition 0: one held state of 10 frames, all right. Repetition 1: a wrong number (finger 2's
// tip on finger 3) in frame 7, the judged half (frames 5-9). Repetition 2: the same mistake in
// frame 2, the unjudged first half: the protocol passes it, the every-frame reading does not.
// Repetition 3: finger 4 reported in 2 of its 5 judged frames (less than half): fails.
TEST(Lack2014Metrics, ProtocolJudgesTheSecondHalfOfEachHeldState) {
  Sequence s;
  for (int rep = 0; rep < 4; ++rep)
    for (int i = 0; i < 10; ++i) {
      const GroundTruth g = truth(rep);
      NumberedFingers nf = right_numbers(g);
      if ((rep == 1 && i == 7) || (rep == 2 && i == 2))
        nf.finger[2].tip = cv::Point2f(g.fingers[3].joints2d[3]);
      if (rep == 3 && i >= 5 && i != 6 && i != 8) nf.finger[4].visible = false;
      s.add(g, nf);
    }
  // A transition between repetitions (not held): never judged by the protocol.
  GroundTruth moving = truth(3, false);
  s.add(moving, std::nullopt);
  const Collected c = s.collected();
  OcclusionStats st;
  std::ostringstream log;
  judge_occlusion(frames_of(c), st, &log);
  EXPECT_EQ(st.repetitions, 4);
  EXPECT_EQ(st.successes, 2) << log.str();         // repetitions 0 and 2
  EXPECT_EQ(st.strict_successes, 1) << log.str();  // repetition 0 only
  EXPECT_NE(log.str().find("repetition 1 state {01234}"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("frame 17: number 2 is on true finger 3"), std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("finger 4 carries its number in 2 of 5 judged frames"),
            std::string::npos)
      << log.str();
  // Errors come from the judged frames only: 4 repetitions x 5 frames x 5 fingers minus the wrong
  // number (rep 1) and the 3 frames without finger 4 (rep 3), each exactly 1 px; the palm 2 px.
  EXPECT_EQ(st.tips_true, 4 * 5 * 5);
  EXPECT_EQ(st.tips_found, 100 - 1 - 3);
  ASSERT_EQ(st.tip_err.size(), 96u);
  for (double e : st.tip_err) EXPECT_NEAR(e, 1.0, 1e-6);
  ASSERT_EQ(st.palm_err.size(), 20u);
  for (double e : st.palm_err) EXPECT_NEAR(e, 2.0, 1e-6);
}

// The every-frame reading's grace: a true finger shown but reported without a number for up to
// `due` frames in a row is no failure; one frame more is.
TEST(Lack2014Metrics, EveryFrameReadingAllowsDueFramesWithoutANumber) {
  for (int missing : {kNumberDueFrames, kNumberDueFrames + 1}) {
    Sequence s;
    for (int i = 0; i < 30; ++i) {
      const GroundTruth g = truth(0);
      NumberedFingers nf = right_numbers(g);
      if (i < missing) nf.finger[3].visible = false;
      s.add(g, nf);
    }
    const auto ok = judge_every_frame(frames_of(s.collected()), kNumberDueFrames);
    ASSERT_EQ(ok.size(), 1u);
    EXPECT_EQ(ok.at(0), missing <= kNumberDueFrames) << missing;
  }
  // A finger the script does not show (folded, some knuckle pixels visible) is not due.
  Sequence s;
  for (int i = 0; i < 30; ++i) {
    GroundTruth g = truth(0);
    g.scripted_visible = 0x1f & ~(1u << 3);
    NumberedFingers nf = right_numbers(g);
    nf.finger[3].visible = false;
    s.add(g, nf);
  }
  EXPECT_TRUE(judge_every_frame(frames_of(s.collected()), kNumberDueFrames).at(0));
}

// lateral_bend: estimates off by +2 (base), -3 (middle), +4 (top) on fingers 1-4; a held frame
// without an estimate counts 85/75/75; frames not held are skipped.
TEST(Lack2014Metrics, AngleErrorsOfKnownOffsetsAndMissingEstimates) {
  Collected c(3);
  GroundTruth g = truth(0);
  for (int k = 1; k < synth::kFingers; ++k) g.angles.finger[k] = {0, 30, 20, 10};
  lack::HandPoseEstimate e;
  for (int k = 1; k < synth::kFingers; ++k) e.angles.finger[k] = {0, 32, 17, 14};
  c[0]["camera.truth"] = Packet::make(g, Timestamp{});
  c[0]["angles.estimate"] = Packet::make(e, Timestamp{});
  c[1]["camera.truth"] = Packet::make(g, Timestamp{});  // no estimate
  GroundTruth moving = g;
  moving.holding = false;
  c[2]["camera.truth"] = Packet::make(moving, Timestamp{});
  c[2]["angles.estimate"] = Packet::make(e, Timestamp{});
  const AngleErrors a = angle_errors(frames_of(c));
  EXPECT_EQ(a.frames, 2);
  EXPECT_EQ(a.estimated, 1);
  ASSERT_EQ(a.err[0].size(), 8u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(a.err[0][k], 2, 1e-9);
    EXPECT_NEAR(a.err[1][k], 3, 1e-9);
    EXPECT_NEAR(a.err[2][k], 4, 1e-9);
    EXPECT_NEAR(a.err[0][4 + k], 85 - 30, 1e-9);
    EXPECT_NEAR(a.err[1][4 + k], 75 - 20, 1e-9);
    EXPECT_NEAR(a.err[2][4 + k], 75 - 10, 1e-9);
  }
}

// The lateral_bend seed split: tuning and held-out seeds are disjoint, and no graph file or test
// runs lateral_bend on a held-out seed (parameters are never chosen by looking at them).
TEST(Lack2014Metrics, LateralBendHeldOutSeedsAreNamedNowhereElse) {
  const std::vector<int> tuning = lateral_bend_seeds(false, false);
  const std::vector<int> held = lateral_bend_seeds(true, false);
  ASSERT_EQ(tuning.size(), 5u);
  ASSERT_EQ(held.size(), 5u);
  for (int s : held) EXPECT_EQ(std::count(tuning.begin(), tuning.end(), s), 0) << s;
  EXPECT_EQ(lateral_bend_seeds(true, true), std::vector<int>{held.front()});
  // No statement or YAML mapping names lateral_bend with a held-out seed ("seed: N", "seed=N").
  namespace fs = std::filesystem;
  int files = 0;
  for (const char* dir : {"graphs", "tests", "benchmarks"})
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::string ext = e.path().extension().string();
      if (ext != ".yaml" && ext != ".cpp" && ext != ".hpp" && ext != ".sh") continue;
      std::ifstream in(e.path());
      const std::string text((std::istreambuf_iterator<char>(in)), {});
      if (text.find("lateral_bend") == std::string::npos) continue;
      ++files;
      for (int s : held) {
        // lateral_bend and the seed in one statement or one YAML mapping
        const std::string seed = "seed[\"=: ,]+" + std::to_string(s) + "(?![0-9])";
        EXPECT_FALSE(std::regex_search(text, std::regex("lateral_bend[^;{}]{0,200}" + seed + "|" +
                                                        seed + "[^;{}]{0,200}lateral_bend")))
            << e.path() << " runs lateral_bend on held-out seed " << s;
      }
    }
  EXPECT_GT(files, 3);
}

}  // namespace
}  // namespace hf::eval::lack2014
