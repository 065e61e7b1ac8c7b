#include <gtest/gtest.h>

#include <cmath>

#include "core/node_runner.hpp"
#include "nodes/joints/lack_base_joints.hpp"
#include "nodes/joints/lack_finger_numbering.hpp"
#include "nodes/joints/lack_joint_angles.hpp"

namespace hf::lack {
namespace {

constexpr double kDeg = CV_PI / 180;
const PalmCircle kPalm{{200, 200}, 30, 700};

// A filled strip 9 px wide from `from` to `to` px away from the palm centre at image angle `deg`.
FingerCluster strip(double deg, double from, double to) {
  FingerCluster c;
  const cv::Point2d d(std::cos(deg * kDeg), std::sin(deg * kDeg)), n(-d.y, d.x);
  for (double s = from; s <= to; s += 0.5)
    for (double w = -4; w <= 4; w += 0.5) {
      const cv::Point2d p = cv::Point2d(kPalm.center) + d * s + n * w;
      c.points.emplace_back(cvRound(p.x), cvRound(p.y));
    }
  std::sort(c.points.begin(), c.points.end(),
            [](cv::Point a, cv::Point b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  c.points.erase(std::unique(c.points.begin(), c.points.end()), c.points.end());
  c.tip = cv::Point2f(kPalm.center) + cv::Point2f(d * to);
  c.tip_depth_mm = 700;
  return c;
}

TEST(LackBaseJoints, PcaAxisAndJointOnTheCircleForAFingerStrip) {
  for (double deg : {-90.0, -60.0, -150.0, 20.0}) {
    const FingerCluster c = strip(deg, 35, 85);
    const FingerObservation f = base_joint(c, kPalm, BaseJointsParams{});
    const cv::Point2d d(std::cos(deg * kDeg), std::sin(deg * kDeg));
    EXPECT_GT(std::abs(f.axis.x * d.x + f.axis.y * d.y), std::cos(1 * kDeg)) << deg;
    EXPECT_NEAR(cv::norm(f.centroid - (kPalm.center + cv::Point2f(d * 60.0))), 0, 1.0) << deg;
    // The walk stops at the first step inside the circle: within one step of radius 30.
    const cv::Point2f expect = kPalm.center + cv::Point2f(d * 30.0);
    EXPECT_LT(cv::norm(f.joint - expect), 1.5) << deg;
    EXPECT_LT(cv::norm(f.joint - kPalm.center), kPalm.radius);
    EXPECT_GE(f.outline.size(), 4u);
  }
}

TEST(LackBaseJoints, WalkTooShortFallsBackToTheCirclePointAndEmptyInput) {
  const FingerCluster c = strip(-90, 80, 120);  // centroid 100 px out: 40 steps do not reach 30
  BaseJointsParams p;
  p.max_steps = 40;
  const FingerObservation f = base_joint(c, kPalm, p);
  EXPECT_LT(cv::norm(f.joint - cv::Point2f(200, 170)), 1.0);
  NodeRunner r("type: lack_base_joints");
  r.step();
  EXPECT_TRUE(r.output("joints").empty());
  FingerClusters cs;
  cs.clusters = {strip(-90, 35, 85), strip(-60, 35, 80)};
  r.set("clusters", cs);
  r.set("palm", kPalm);
  r.step();
  ASSERT_NE(r.get<BaseJoints>("joints"), nullptr);
  EXPECT_EQ(r.get<BaseJoints>("joints")->fingers.size(), 2u);
}

// Back of a right hand to the camera, fingers up: thumb on the image's left.
const double kAngle[5] = {-170, -125, -95, -70, -45};

FingerObservation obs(int finger, double turn = 0) {
  const double a = (kAngle[finger] + turn) * kDeg;
  const cv::Point2f d(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
  FingerObservation o;
  o.joint = kPalm.center + d * 30.f;
  o.centroid = kPalm.center + d * 55.f;
  o.tip = kPalm.center + d * 80.f;
  o.axis = d;
  o.tip_depth_mm = 700;
  const cv::Point2f n(-d.y, d.x);
  for (float s : {40.f, 75.f})
    for (float w : {-5.f, 5.f}) o.outline.push_back(kPalm.center + d * s + n * w);
  std::swap(o.outline[2], o.outline[3]);
  return o;
}

BaseJoints fingers(std::initializer_list<int> ids, double turn = 0) {
  BaseJoints b;
  for (int i : ids) b.fingers.push_back(obs(i, turn));
  return b;
}

std::string visible(const NumberedFingers& f) {
  std::string s;
  for (int k = 0; k < 5; ++k)
    if (f.finger[k].visible) {
      // Which true finger it is: the one whose tip it carries.
      int who = -1;
      for (int j = 0; j < 5; ++j)
        if (cv::norm(f.finger[k].tip - obs(j).tip) < 1) who = j;
      s += static_cast<char>('0' + k);
      if (who != k) s += '?', s += static_cast<char>('0' + who);
    }
  return s;
}

TEST(LackFingerNumbering, InitialisesTracksHidesAndReassignsByTheJointMap) {
  // hide_settling off: the numbers are shown from the first frame a finger is back
  NodeRunner r("type: lack_finger_numbering\nparams: { hide_settling: false }");
  const auto step = [&](const BaseJoints& b) {
    r.set("joints", b);
    r.set("palm", kPalm);
    r.step();
    return visible(r.output("fingers").get<NumberedFingers>());
  };
  r.set("palm", kPalm);
  r.set("joints", fingers({1, 2}));
  r.step();
  EXPECT_FALSE(r.output("fingers").get<NumberedFingers>().initialised) << "needs five fingers";
  // Given in scrambled order: numbered by angle, the thumb at the wider gap.
  EXPECT_EQ(step(fingers({3, 0, 4, 1, 2})), "01234");
  EXPECT_EQ(step(fingers({0, 1, 4})), "014");      // Alg. 5 keeps, Alg. 6 hides 2 and 3
  EXPECT_EQ(step(fingers({0, 1, 3, 4})), "0134");  // two hidden: the joint map decides
  EXPECT_EQ(step(fingers({1})), "1");
  EXPECT_EQ(step(fingers({1, 2})), "12");
  EXPECT_EQ(step(fingers({0, 1, 2, 3, 4})), "01234");
  r.step();  // no palm: the numbering waits (lost_frames) before forgetting
  EXPECT_TRUE(r.output("fingers").empty());
}

TEST(LackFingerNumbering, ThumbSideAndReset) {
  NodeRunner r("type: lack_finger_numbering\nparams: { thumb_side: right }");
  r.set("joints", fingers({0, 1, 2, 3, 4}));
  r.set("palm", kPalm);
  r.step();
  const NumberedFingers& f = r.output("fingers").get<NumberedFingers>();
  EXPECT_GT(f.finger[0].tip.x, f.finger[4].tip.x) << "thumb forced to the right end";
  r.reset();
  r.set("joints", fingers({1, 2}));
  r.set("palm", kPalm);
  r.step();
  EXPECT_FALSE(r.output("fingers").get<NumberedFingers>().initialised);
}

// A finger still emerging at an ambiguous angle (the thumb coming out from behind the palm nearer
// the index finger's joint) is renumbered while it settles: it ends as the thumb. Without the
// settling (settle_frames 0) the first guess sticks, which is what the occlusion runs showed.
std::string emerging_thumb(int settle_frames, bool hide = false,
                           std::vector<std::string>* shown = nullptr) {
  NodeRunner r(
      "type: lack_finger_numbering\nparams: { settle_frames: " + std::to_string(settle_frames) +
      ", hide_settling: " + (hide ? "true" : "false") + " }");
  const auto step = [&](const BaseJoints& b) {
    r.set("joints", b);
    r.set("palm", kPalm);
    r.step();
    return visible(r.output("fingers").get<NumberedFingers>());
  };
  EXPECT_EQ(step(fingers({0, 1, 2, 3, 4})), "01234");
  EXPECT_EQ(step(fingers({4})), "4");
  // -135 degrees (10 from the index finger's -125, 35 from the thumb's -170), then 7 degrees a
  // frame (6.7 px at the centroid: Alg. 5 tracks it) to the thumb's place.
  for (double turn = 35; turn > 0; turn -= 7) {
    BaseJoints b = fingers({4});
    b.fingers.push_back(obs(0, turn));
    const std::string v = step(b);
    if (shown) shown->push_back(v);
  }
  std::string last;
  for (int i = 0; i < 10; ++i) {
    last = step(fingers({0, 4}));
    if (shown) shown->push_back(last);
  }
  return last;
}

TEST(LackFingerNumbering, AnEmergingFingerIsRenumberedUntilItSettles) {
  EXPECT_EQ(emerging_thumb(8), "04");
  EXPECT_EQ(emerging_thumb(0), "1?04") << "the first guess sticks without settling";
}

// hide_settling: while the thumb settles it has no number (never a provisional wrong one); it is
// shown, as the thumb, once it has kept that number for settle_frames frames.
TEST(LackFingerNumbering, ASettlingFingerIsShownWithoutANumber) {
  std::vector<std::string> with, without;
  EXPECT_EQ(emerging_thumb(8, true, &with), "04");
  emerging_thumb(8, false, &without);
  ASSERT_EQ(with.size(), 15u);  // 5 emerging frames, then 10 in place
  // "4" (thumb unnumbered) for at least settle_frames - 1 = 7 frames (the window starts again
  // when the joint map renumbers it), then "04" to the end; never a wrong number.
  size_t hidden = 0;
  while (hidden < with.size() && with[hidden] == "4") ++hidden;
  EXPECT_GE(hidden, 7u);
  EXPECT_LE(hidden, 12u);
  for (size_t i = hidden; i < with.size(); ++i) EXPECT_EQ(with[i], "04") << "frame " << i;
  // without it, the first frames back show the thumb under the index finger's number
  ASSERT_FALSE(without.empty());
  EXPECT_EQ(without[0].substr(0, 1), "1") << without[0];
  // settle_frames 0: nothing to hide, the first guess sticks as before
  EXPECT_EQ(emerging_thumb(0, true), "1?04");
}

TEST(LackFingerNumbering, AClusterTowardsTheWristIsNoFinger) {
  NodeRunner r("type: lack_finger_numbering\nparams: { hide_settling: false }");
  const auto step = [&](const BaseJoints& b) {
    r.set("joints", b);
    r.set("palm", kPalm);
    r.step();
    return visible(r.output("fingers").get<NumberedFingers>());
  };
  EXPECT_EQ(step(fingers({0, 1, 2, 3, 4})), "01234");
  // The wrist gap runs from the little finger (-45) to the thumb (190 = -170): its middle is at
  // 72.5 degrees. A forearm cluster at 80 degrees, 45 px out.
  FingerObservation forearm = obs(0, 250);
  BaseJoints b = fingers({0, 4});
  b.fingers.insert(b.fingers.begin() + 1, forearm);
  EXPECT_EQ(step(b), "04") << "not numbered, and the order check does not shift the thumb";
  // Four fingers and the forearm are not five fingers: no re-initialisation.
  b = fingers({0, 1, 2, 4});
  b.fingers.push_back(forearm);
  EXPECT_EQ(step(b), "0124");
  // Switched off, the forearm takes a hidden finger's number.
  NodeRunner off(
      "type: lack_finger_numbering\nparams: { wrist_sector_deg: 0, hide_settling: false }");
  off.set("joints", fingers({0, 1, 2, 3, 4}));
  off.set("palm", kPalm);
  off.step();
  b = fingers({0, 4});
  b.fingers.push_back(forearm);
  off.set("joints", b);
  off.set("palm", kPalm);
  off.step();
  int numbered = 0;
  for (const NumberedFinger& f : off.output("fingers").get<NumberedFingers>().finger)
    numbered += f.visible;
  EXPECT_EQ(numbered, 3);
}

NumberedFingers bent_finger(double base_deg, double chord_len_mm, bool invert) {
  // One index finger: joint 40 px above the palm centre at the palm depth, its tip nearer the
  // camera so that the joint -> tip direction is `base_deg` out of the palm plane (or, with the
  // inversion, the chord of the model finger flexed by base_deg).
  NumberedFingers nf;
  nf.initialised = true;
  nf.palm = {{320, 240}, 30, 700};
  const double phi = invert ? [&] {
    double y = 0, z = 0, cum = 0;
    const auto& len = hf::synth::default_dimensions().length[1];
    const double a[3] = {base_deg, base_deg * 0.9, base_deg * 0.9};
    for (int k = 0; k < 3; ++k) {
      cum += a[k];
      y += len[k] * std::cos(cum * kDeg);
      z += len[k] * std::sin(cum * kDeg);
    }
    return std::atan2(z, y) / kDeg;
  }() : base_deg;
  NumberedFinger& g = nf.finger[1];
  g.visible = true;
  g.joint = {320, 200};
  const double along = chord_len_mm * std::cos(phi * kDeg);
  const double up = chord_len_mm * std::sin(phi * kDeg);
  const double zt = 700 - up;
  // Back-project the joint at 700 mm, step `along` mm upwards in the palm plane, project the tip.
  const double yj = (200 - 239.5) * 700 / 525.0;
  g.tip = {320, static_cast<float>((yj - along) * 525 / zt + 239.5)};
  g.tip_depth_mm = static_cast<float>(zt);
  return nf;
}

TEST(LackJointAngles, ChordAngleAndInversionRecoverTheFlexion) {
  JointAnglesParams p;
  p.chord_inversion = false;
  for (double b : {0.0, 20.0, 45.0}) {
    const HandPoseEstimate e = estimate_pose(bent_finger(b, 60, false), p);
    EXPECT_NEAR(e.angles.finger[1].base, b, 0.5) << b;
    EXPECT_NEAR(e.angles.finger[1].middle, 0.9 * e.angles.finger[1].base, 1e-9);
    EXPECT_NEAR(e.angles.finger[1].abduction, 0, 0.5);
  }
  p.chord_inversion = true;
  p.top_factor = 1.0;
  for (double b : {10.0, 40.0, 60.0}) {
    const HandPoseEstimate e = estimate_pose(bent_finger(b, 50, true), p);
    EXPECT_NEAR(e.angles.finger[1].base, b, 0.6) << b;
  }
  const HandPoseEstimate e = estimate_pose(bent_finger(10, 50, false), p);
  EXPECT_EQ(e.angles.finger[2].base, 85);    // hidden (Alg. 9)
  EXPECT_EQ(e.angles.finger[2].middle, 75);  // hidden (Alg. 10)
  EXPECT_EQ(e.angles.finger[0].base, 45);    // hidden thumb
  EXPECT_NEAR(e.joint3d[1].z, 700, 1e-3);    // joints at the palm depth (Sec. 3.5.1)
}

TEST(LackJointAngles, MedianSuppressesASpikeAndNoHandHoldsThePose) {
  NodeRunner r("type: lack_joint_angles\nparams: { median_window: 5, chord_inversion: false }");
  for (int i = 0; i < 5; ++i) {
    r.set("fingers", bent_finger(i == 2 ? 60 : 20, 60, false));
    r.step();
    EXPECT_NEAR(r.output("angles").get<hf::synth::HandAngles>().finger[1].base, 20, 0.5) << i;
  }
  r.step();  // no hand: no estimate, the simulation keeps the last angles
  EXPECT_TRUE(r.output("estimate").empty());
  EXPECT_NEAR(r.output("angles").get<hf::synth::HandAngles>().finger[1].base, 20, 0.5);
}

}  // namespace
}  // namespace hf::lack
