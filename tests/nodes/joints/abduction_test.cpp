// theta1 (abduction, Algorithm 8) in the ground truth's convention: a rendered spread hand, seen
// from the palm side and from the back, upright and turned in the image, through
// lack_joint_angles; the numbered fingers as the chain's earlier stages give them (true tips,
// base joints; rendered_hand.hpp).
#include <gtest/gtest.h>

#include "core/node_runner.hpp"
#include "nodes/joints/lack_joint_angles.hpp"
#include "tests/nodes/joints/rendered_hand.hpp"

namespace hf::lack {
namespace {

using hf::synth::HandAngles;
using test::render_posed;
using test::Scene;

HandAngles spread_hand() {
  HandAngles a = hf::synth::open_hand();
  a.finger[1].abduction = 10;
  a.finger[2].abduction = 2;
  a.finger[3].abduction = -8;
  a.finger[4].abduction = -16;
  return a;
}

HandAngles estimate(const Scene& s) {
  NodeRunner r("type: lack_joint_angles\nparams: { median_window: 1 }");
  r.set("fingers", s.fingers);
  r.step();
  return r.output("angles").get<HandAngles>();
}

TEST(LackAbduction, SpreadFingersGetTheTruthsSignAndSizeFromEitherSideAndAnyRoll) {
  const HandAngles truth = spread_hand();
  for (const bool back : {false, true})
    for (const double roll : {0.0, 35.0, -50.0}) {
      const cv::Matx33d R = hf::synth::rotate_camera_axes(
          back ? hf::synth::back_facing_camera() : hf::synth::palm_facing_camera(), 0, 0, roll);
      const Scene s = render_posed(truth, R);
      for (int f = 1; f < kFingers; ++f) ASSERT_TRUE(s.fingers.finger[f].visible) << f;
      const HandAngles a = estimate(s);
      const std::string where = (back ? "back, roll " : "palm, roll ") + std::to_string(roll);
      // The hand's axis is where the visible fingers fan about, so each estimate may carry their
      // mean abduction (-3 here); the spread between fingers is free of it.
      for (int f = 1; f < kFingers; ++f)
        EXPECT_NEAR(a.finger[f].abduction, truth.finger[f].abduction, 4.5) << where << " " << f;
      EXPECT_GT(a.finger[1].abduction, 5) << where;
      EXPECT_LT(a.finger[4].abduction, -10) << where;
      EXPECT_NEAR(a.finger[1].abduction - a.finger[4].abduction,
                  truth.finger[1].abduction - truth.finger[4].abduction, 3.0)
          << where;
      EXPECT_NEAR(a.finger[2].abduction - a.finger[3].abduction,
                  truth.finger[2].abduction - truth.finger[3].abduction, 3.0)
          << where;
    }
}

TEST(LackAbduction, OneFingerKeepsTheLastHandFrameAndFingersTogetherReadAsTogether) {
  // Fingers closed together (all at their rest direction): every abduction near 0.
  HandAngles together = hf::synth::open_hand();
  for (int f = 1; f < kFingers; ++f) together.finger[f].abduction = 0;
  const cv::Matx33d R = hf::synth::rotate_camera_axes(hf::synth::palm_facing_camera(), 0, 0, 20);
  const Scene s = render_posed(together, R);
  NodeRunner r("type: lack_joint_angles\nparams: { median_window: 1 }");
  r.set("fingers", s.fingers);
  r.step();
  const HandAngles a = r.output("angles").get<HandAngles>();
  for (int f = 1; f < kFingers; ++f) EXPECT_NEAR(a.finger[f].abduction, 0, 2.0) << f;
  // Then only the index finger, abducted by 12: the frame of the last frame measures it.
  HandAngles one = together;
  one.finger[1].abduction = 12;
  Scene s1 = render_posed(one, R);
  for (int f = 0; f < kFingers; ++f)
    if (f != 1) s1.fingers.finger[f].visible = false;
  r.set("fingers", s1.fingers);
  r.step();
  EXPECT_NEAR(r.output("angles").get<HandAngles>().finger[1].abduction, 12, 2.5);
  // A fresh node has no frame yet: the lone finger's abduction is unknown and reported as 0.
  EXPECT_EQ(estimate(s1).finger[1].abduction, 0);
}

TEST(LackAbduction, AFingerModelListOfTheWrongLengthIsAConfigError) {
  try {
    NodeRunner r("type: lack_joint_angles\nparams: { rest_splay_deg: [0, 5, 0] }");
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("rest_splay_deg: expected 5 values"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hf::lack
