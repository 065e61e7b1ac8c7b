// The joint-angle estimators against a hand of other proportions than the synthetic one: its
// fingers longer, with another phalanx ratio, thicker. Rendered with those
// dimensions and given them as the nodes' finger model parameters, both estimators measure the
// flexion as well as on the synthetic hand; with their default model (the synthetic hand's
// table) they do not, so the tests would notice an estimator that read the renderer's table.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/node_runner.hpp"
#include "nodes/joints/finger_model.hpp"
#include "nodes/joints/lack_depth_angles.hpp"
#include "nodes/joints/lack_joint_angles.hpp"
#include "tests/nodes/joints/rendered_hand.hpp"

namespace hf::lack {
namespace {

using hf::synth::HandAngles;
using hf::synth::HandDimensions;

// Fingers 1.3 x (proximal) / 1.15 x (middle) / 0.9 x (distal) the synthetic phalanges and
// 1.12 x as thick. The palm (its capsules) is not part of the estimators' model and the base
// joints stay where it ends.
HandDimensions other_hand() {
  HandDimensions d = hf::synth::default_dimensions();
  for (int f = 0; f < kFingers; ++f) {
    const double len_scale[3] = {1.3, 1.15, 0.9};
    for (int k = 0; k < 3; ++k) {
      d.length[f][k] *= len_scale[k];
      d.radius[f][k] *= 1.12;
    }
  }
  return d;
}

std::string list(const std::vector<double>& v) {
  std::ostringstream s;
  s << '[';
  for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  return s.str() + ']';
}

// The finger model parameters of `d`, as a graph file would give them.
std::string model_params(const HandDimensions& d) {
  const FingerModelLists l = finger_model_lists(d);
  return ", phalanx_mm: " + list(l.phalanx_mm) +
         ", phalanx_radius_mm: " + list(l.phalanx_radius_mm) +
         ", base_joint_mm: " + list(l.base_joint_mm) +
         ", rest_splay_deg: " + list(l.rest_splay_deg);
}

HandAngles run_node(const std::string& type, const test::Scene& s, const std::string& params) {
  NodeRunner r("type: " + type + "\nparams: { median_window: 1" + params + " }");
  r.set("fingers", s.fingers);
  if (type == "lack_depth_angles") {
    r.set("clusters", s.clusters);
    r.set("depth", s.depth);
  }
  r.step();
  return r.output("angles").get<HandAngles>();
}

// Mean |base - truth| over fingers 1-4 and the bends.
struct Errors {
  double base = 0, middle = 0;
};

TEST(FingerModel, DefaultListsAreTheSyntheticTableAndRoundTrip) {
  const HandDimensions& t = hf::synth::default_dimensions();
  const FingerModelLists& l = default_finger_model();
  ASSERT_EQ(l.phalanx_mm.size(), 15u);
  ASSERT_EQ(l.rest_splay_deg.size(), 5u);
  // index: 34, 21, 17 mm (nodes/synth/hand_model.cpp)
  EXPECT_EQ(l.phalanx_mm[3], 34);
  EXPECT_EQ(l.phalanx_mm[4], 21);
  EXPECT_EQ(l.phalanx_mm[5], 17);
  EXPECT_EQ(l.base_joint_mm[0], 36);  // thumb base joint x
  const HandDimensions back = finger_model(finger_model_lists(other_hand()));
  for (int f = 0; f < kFingers; ++f) {
    EXPECT_EQ(back.length[f], other_hand().length[f]) << f;
    EXPECT_EQ(back.radius[f], other_hand().radius[f]) << f;
    EXPECT_EQ(back.base_joint[f], other_hand().base_joint[f]) << f;
    EXPECT_EQ(back.rest_splay[f], t.rest_splay[f]) << f;
  }
  FingerModelLists bad = l;
  bad.phalanx_mm.pop_back();
  try {
    finger_model(bad);
    FAIL() << "a list of 14 phalanges was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "phalanx_mm: expected 15 values (three per finger: thumb, index, middle, ring, "
              "little), got 14");
  }
}

// lack_depth_angles fits the model finger to the depth: with the other hand's model it finds the
// other hand's flexion (measured: mean base/middle error 1.1/1.2 degrees; the index and little
// finger at 20 degrees 5 degrees too high in the base, their middle lower, along the base/middle
// ridge, where the synthetic hand is within 1.1); with the synthetic hand's model 11/14 degrees.
TEST(FingerModel, DepthFitMeasuresAHandOfOtherProportionsGivenItsModel) {
  const HandDimensions d = other_hand();
  const double cases[][3] = {{20, 18, 18}, {40, 36, 36}, {55, 30, 30}};
  Errors own, wrong;
  int n = 0;
  for (const auto& c : cases) {
    const test::Scene s = test::render(test::bent(c[0], c[1], c[2]), 0, d);
    ASSERT_EQ(s.clusters.clusters.size(), 5u) << c[0];
    const HandAngles a = run_node("lack_depth_angles", s, model_params(d));
    const HandAngles b = run_node("lack_depth_angles", s, "");
    for (int f = 1; f < kFingers; ++f, ++n) {
      EXPECT_NEAR(a.finger[f].base, c[0], 6.0) << "finger " << f << " base " << c[0];
      EXPECT_NEAR(a.finger[f].middle, c[1], 5.0) << "finger " << f << " base " << c[0];
      own.base += std::abs(a.finger[f].base - c[0]);
      own.middle += std::abs(a.finger[f].middle - c[1]);
      wrong.base += std::abs(b.finger[f].base - c[0]);
      wrong.middle += std::abs(b.finger[f].middle - c[1]);
    }
  }
  std::printf(
      "depth fit, other hand: mean error base/middle %.2f/%.2f deg with its model, "
      "%.2f/%.2f with the synthetic hand's\n",
      own.base / n, own.middle / n, wrong.base / n, wrong.middle / n);
  EXPECT_LE(own.base / n, 2.0);
  EXPECT_LE(own.middle / n, 2.0);
  EXPECT_GT(wrong.base + wrong.middle, 4 * (own.base + own.middle));
}

// lack_joint_angles inverts the joint -> tip chord through the model finger's phalanx lengths:
// given the other hand's, it recovers the other hand's base flexion (the fingers bent with the
// thesis' coupling, middle = 0.9 x base, top = middle, as the inversion assumes) as well as the
// synthetic hand's (there too the middle and ring finger read 15 at 20 degrees: the joint at the
// palm depth, Sec. 3.5.1); with the synthetic hand's lengths it is off by more.
TEST(FingerModel, ChordInversionMeasuresAHandOfOtherProportionsGivenItsLengths) {
  const HandDimensions d = other_hand();
  const std::string lengths = ", phalanx_mm: " + list(finger_model_lists(d).phalanx_mm);
  double own = 0, wrong = 0;
  int n = 0;
  for (double b : {20.0, 40.0, 60.0}) {
    const test::Scene s = test::render(test::bent(b, 0.9 * b, 0.9 * b), 0, d);
    const HandAngles a = run_node("lack_joint_angles", s, lengths);
    const HandAngles w = run_node("lack_joint_angles", s, "");
    for (int f = 1; f < kFingers; ++f, ++n) {
      EXPECT_NEAR(a.finger[f].base, b, 5.5) << "finger " << f << " base " << b;
      own += std::abs(a.finger[f].base - b);
      wrong += std::abs(w.finger[f].base - b);
    }
  }
  std::printf(
      "chord inversion, other hand: mean base error %.2f deg with its lengths, %.2f with "
      "the synthetic hand's\n",
      own / n, wrong / n);
  EXPECT_LE(own / n, 2.5);
  EXPECT_GT(wrong, 1.5 * own);
}

}  // namespace
}  // namespace hf::lack
