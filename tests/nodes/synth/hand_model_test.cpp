#include <gtest/gtest.h>

#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/hand_model.hpp"
#include "nodes/synth/raster.hpp"
#include "nodes/synth/sequences.hpp"

namespace hf::synth {
namespace {

TEST(HandModel, ProportionsMatchTheDocuments) {
  const HandModel m;
  HandPose p{palm_facing_camera(), {0, 0, 400}};
  HandAngles straight;
  const HandSkeleton s = m.skeleton(straight, p, 1.0);
  // AR paper: palm centre to middle fingertip 10 cm; issue: ~100 mm.
  EXPECT_NEAR(cv::norm(s.joints[2][3] - s.palm_center), 101.0, 3.0);
  // Middle finger from its base joint to the tip ~77 mm (the issue: ~80 mm).
  EXPECT_NEAR(cv::norm(s.joints[2][3] - s.joints[2][0]), 77.0, 1.0);
  const HandSkeleton half = m.skeleton(straight, p, 0.8);
  EXPECT_NEAR(cv::norm(half.joints[2][3] - half.palm_center), 0.8 * 101.0, 2.5);
}

TEST(HandModel, FlexionBendsTowardsThePalmSide) {
  const HandModel m;
  // Palm towards the camera: the palm side is -z in the camera frame, so a flexed finger's tip
  // comes nearer the camera than its base joint.
  HandPose p{palm_facing_camera(), {0, 0, 500}};
  HandAngles a;
  a.finger[1] = {0, 90, 0, 0};
  const HandSkeleton s = m.skeleton(a, p, 1.0);
  EXPECT_LT(s.joints[1][3].z, s.joints[1][0].z - 40);
  EXPECT_NEAR(s.joints[1][1].z, s.joints[1][0].z - 34,
              0.5);  // proximal phalanx points at the camera
}

TEST(HandModel, AbductionTowardsTheThumbIsPositive) {
  const HandModel m;
  HandPose p;  // identity: hand frame = camera frame, +x towards the thumb
  HandAngles a, b;
  b.finger[2].abduction = 20;
  const double x0 = m.skeleton(a, p, 1).joints[2][3].x, x1 = m.skeleton(b, p, 1).joints[2][3].x;
  EXPECT_GT(x1, x0 + 20);
}

TEST(HandModel, JsonRoundTrip) {
  HandAngles a = open_hand();
  a.finger[3].top = 42.5;
  const HandAngles b = nlohmann::json(a).get<HandAngles>();
  EXPECT_DOUBLE_EQ(b.finger[3].top, 42.5);
  EXPECT_DOUBLE_EQ(b.finger[0].abduction, a.finger[0].abduction);
  HandPose p{rotate_camera_axes(back_facing_camera(), 10, 20, 30), {1, 2, 3}};
  const HandPose q = nlohmann::json(p).get<HandPose>();
  EXPECT_LT(cv::norm(p.R - q.R), 1e-12);
  EXPECT_EQ(q.t, p.t);
}

TEST(Raster, CapsuleDepthMatchesGeometry) {
  const Camera cam;
  const Rasterizer ras(cam);
  Buffers buf;
  buf.reset(cam);
  // A capsule along x at depth 500 mm with radius 10: the nearest surface is 490 mm away.
  ras.draw(Primitive::capsule({-50, 0, 500}, {50, 0, 500}, 10, kLabelPalm, 0), buf);
  const float z =
      buf.depth.at<float>(static_cast<int>(cam.cy + 0.5), static_cast<int>(cam.cx + 0.5));
  EXPECT_NEAR(z, 490.0, 0.05);
  EXPECT_EQ(buf.label.at<uint8_t>(240, 320), kLabelPalm);
  EXPECT_EQ(buf.label.at<uint8_t>(240, 500), 0);  // x = 500 px is beyond the capsule's end
}

TEST(Sequences, OcclusionScriptsFollowTheThesisFigures) {
  SequenceOptions o;
  o.name = "occlusion_2";
  const Sequence s(o);
  std::vector<unsigned> held;
  for (int64_t n = 0; n < s.frames(); ++n) {
    const HandFrame f = s.at(n);
    if (f.holding && (held.empty() || held.back() != f.scripted_visible))
      held.push_back(f.scripted_visible);
  }
  // {01234} -> {4} -> {04} -> {014} -> {0124} -> {01234}
  const std::vector<unsigned> want = {0x1f, 0x10, 0x11, 0x13, 0x17, 0x1f};
  EXPECT_EQ(held, want);
}

TEST(Sequences, LateralBendHoldsTheTableAngles) {
  SequenceOptions o;
  o.name = "lateral_bend";
  const Sequence s(o);
  std::vector<double> base;
  for (int64_t n = 0; n < s.frames(); ++n) {
    const HandFrame f = s.at(n);
    const double b = f.angles.finger[2].base;
    if (f.holding && (base.empty() || std::abs(base.back() - b) > 1e-9)) base.push_back(b);
  }
  const std::vector<double> want = {4, 90, 72, 65, 52, 40};  // open, then Table 5.1 theta2
  ASSERT_EQ(base.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(base[i], want[i], 1e-9);
}

// Every frame of every sequence, the last ones included (the pointer sequences end on a hover
// after their repetitions), belongs to one of the repetitions and has its hand size.
TEST(Sequences, EveryFrameBelongsToARepetition) {
  for (const char* name : {"palm_pose", "occlusion_1", "lateral_bend", "swipe_left", "swipe_up",
                           "gestures", "hover", "wander", "no_hand", "distractors"}) {
    SequenceOptions o;
    o.name = name;
    o.repeat = 2;
    const Sequence seq(o);
    for (int64_t f = 0; f < seq.frames() + 5; ++f) {
      const HandFrame h = seq.at(f);
      ASSERT_GE(h.repetition, 0) << name << ' ' << f;
      ASSERT_LT(h.repetition, 2) << name << ' ' << f;
      ASSERT_GE(h.scale, 0.94) << name << ' ' << f;
      ASSERT_LE(h.scale, 1.06) << name << ' ' << f;
    }
  }
}

TEST(Sequences, SameSeedSameTimelineOtherSeedOther) {
  SequenceOptions o;
  o.name = "occlusion_1";
  o.repeat = 3;
  const Sequence a(o), b(o);
  o.seed = 2;
  const Sequence c(o);
  EXPECT_EQ(a.frames(), b.frames());
  EXPECT_EQ(a.at(100).pose.t, b.at(100).pose.t);
  EXPECT_NE(a.at(100).pose.t, c.at(100).pose.t);
}

}  // namespace
}  // namespace hf::synth
