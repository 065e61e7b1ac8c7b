#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/node_runner.hpp"
#include "nodes/joints/lack_depth_angles.hpp"
#include "nodes/synth/hand_model.hpp"
#include "nodes/synth/raster.hpp"
#include "tests/nodes/joints/rendered_hand.hpp"

namespace hf::lack {
namespace {

using hf::synth::HandAngles;
using test::bent;
using test::render;
using test::Scene;

hf::synth::HandAngles run(const Scene& s, const std::string& params = "") {
  NodeRunner r("type: lack_depth_angles\nparams: { median_window: 1" + params + " }");
  r.set("fingers", s.fingers);
  r.set("clusters", s.clusters);
  r.set("depth", s.depth);
  r.step();
  return r.output("angles").get<hf::synth::HandAngles>();
}

// Fingers bent towards the camera at known angles (middle = 0.9 x base, top = middle: the
// coupling of the fit, and an uncoupled bend): the flexion within 3 degrees (base) and 5 (middle,
// top), where the 2D chord of Algorithm 8 sees a strongly foreshortened finger.
TEST(LackDepthAngles, FlexionOfRenderedFingersBentTowardsTheCamera) {
  const double cases[][3] = {{0, 0, 0}, {20, 18, 18}, {40, 36, 36}, {40, 20, 20}, {55, 30, 30}};
  for (const auto& c : cases) {
    const Scene s = render(bent(c[0], c[1], c[2]));
    ASSERT_EQ(s.clusters.clusters.size(), 5u) << c[0];
    const HandAngles a = run(s);
    for (int f = 1; f < kFingers; ++f) {
      EXPECT_NEAR(a.finger[f].base, c[0], 3.0) << "finger " << f << " base " << c[0];
      EXPECT_NEAR(a.finger[f].middle, c[1], 5.0) << "finger " << f << " base " << c[0];
      EXPECT_NEAR(a.finger[f].top, c[2], 5.0) << "finger " << f << " base " << c[0];
    }
  }
}

// The default search (coarse grids on few points + compass search) against the dense grids
// (`dense_search: true`, the previous search, ~6x the cost evaluations) on the same rendered
// fingers: coupled and uncoupled bends up to a curled finger, straight and tilted palms. Both see
// the same cost; the fast search may stop in another point of the base/middle ridge, so the
// tolerance is 3 degrees for the base and 5 for the middle and top (the grids' own resolution is
// 0.5; a search stuck on its coarse grid is off by 5-10), and per finger the fast result is no
// further from the truth than the dense one plus 2.5. Bends up to 55 degrees base, the range the
// fit is tested for above: at 60/45 and 65/50/53 both searches miss single fingers by 10-30
// degrees along the ridge (the middle finger at ~97 base for 65/50/53), each differently.
TEST(LackDepthAngles, FastSearchAgreesWithTheDenseGrids) {
  const double cases[][4] = {{0, 0, 0, 0},    {20, 18, 18, 0},  {40, 36, 36, 0}, {40, 20, 20, 0},
                             {55, 30, 30, 0}, {30, 27, 27, 12}, {52, 40, 41, -8}};
  for (const auto& c : cases) {
    const Scene s = render(bent(c[0], c[1], c[2]), c[3]);
    ASSERT_EQ(s.clusters.clusters.size(), 5u) << c[0];
    const HandAngles fast = run(s);
    const HandAngles dense = run(s, ", dense_search: true");
    for (int f = 1; f < kFingers; ++f) {
      const auto& a = fast.finger[f];
      const auto& d = dense.finger[f];
      const std::string what = "finger " + std::to_string(f) + " case " + std::to_string(c[0]) +
                               "/" + std::to_string(c[1]) + " tilt " + std::to_string(c[3]);
      EXPECT_NEAR(a.base, d.base, 3.0) << what;
      EXPECT_NEAR(a.middle, d.middle, 5.0) << what;
      EXPECT_NEAR(a.top, d.top, 5.0) << what;
      EXPECT_LE(std::abs(a.base - c[0]), std::abs(d.base - c[0]) + 2.5) << what;
      EXPECT_LE(std::abs(a.middle - c[1]), std::abs(d.middle - c[1]) + 2.5) << what;
    }
  }
}

// The compass search's result is a local minimum of the cost it is given, and the coupling prior
// pulls the middle joint towards middle_factor x base: with a large coupling_weight an uncoupled
// bend (40/20) is fitted nearer the coupling (middle 36) than with the prior off.
TEST(LackDepthAngles, CouplingPriorPullsTowardsTheCoupling) {
  const Scene s = render(bent(40, 20, 20));
  ASSERT_EQ(s.clusters.clusters.size(), 5u);
  const HandAngles off = run(s, ", coupling_weight: 0");
  const HandAngles strong = run(s, ", coupling_weight: 50");
  for (int f = 1; f < kFingers; ++f) {
    EXPECT_NEAR(off.finger[f].middle, 20, 5.0) << f;
    EXPECT_LT(std::abs(strong.finger[f].middle - 0.9 * strong.finger[f].base),
              std::abs(off.finger[f].middle - 0.9 * off.finger[f].base))
        << f;
    EXPECT_NEAR(strong.finger[f].middle, 0.9 * strong.finger[f].base, 3.0) << f;
  }
}

// The palm plane is measured, not assumed: a palm tilted 12 degrees about the camera x axis
// leaves the fitted flexion within the same tolerance.
TEST(LackDepthAngles, TiltedPalmPlane) {
  const Scene s = render(bent(30, 27, 27), 12);
  ASSERT_EQ(s.clusters.clusters.size(), 5u);
  const HandAngles a = run(s);
  for (int f = 1; f < kFingers; ++f) EXPECT_NEAR(a.finger[f].base, 30, 3.0) << f;
}

// Without depth pixels (a hole over the fingers) or without the depth input the node falls back
// to Algorithms 8-10; hidden fingers take the thesis' 85/75 (Alg. 9/10); bad depth type throws.
TEST(LackDepthAngles, FallbacksAndBadInput) {
  Scene s = render(bent(40, 36, 36));
  s.fingers.finger[3].visible = false;
  NodeRunner r("type: lack_depth_angles\nparams: { median_window: 1 }");
  r.set("fingers", s.fingers);
  r.step();
  const HandAngles plain = r.output("angles").get<HandAngles>();
  const HandPoseEstimate alg = estimate_pose(s.fingers, JointAnglesParams{});
  for (int f = 0; f < kFingers; ++f)
    EXPECT_DOUBLE_EQ(plain.finger[f].base, alg.angles.finger[f].base);
  const HandAngles a = run(s);
  EXPECT_DOUBLE_EQ(a.finger[3].base, 85);
  EXPECT_DOUBLE_EQ(a.finger[3].middle, 75);
  EXPECT_NEAR(a.finger[1].base, 40, 3.0);
  Scene holes = s;
  for (const auto& c : holes.clusters.clusters)
    for (const cv::Point& p : c.points) holes.depth.at<uint16_t>(p) = 0;
  const HandAngles h = run(holes);
  EXPECT_DOUBLE_EQ(h.finger[1].base, alg.angles.finger[1].base);
  NodeRunner bad("type: lack_depth_angles");
  bad.set("fingers", s.fingers);
  bad.set("clusters", s.clusters);
  bad.set("depth", cv::Mat(480, 640, CV_32FC1, cv::Scalar(700)));
  EXPECT_THROW(bad.step(), std::exception);
}

// A finger the numbering reports hidden (Alg. 6) is fitted to the depth along the line where it
// was last seen: the open hand first, then the fingers curled towards the camera and hidden.
TEST(LackDepthAngles, HiddenFingersFromTheDepthAlongTheirLastLine) {
  const Scene open = render(bent(5, 5, 5));
  const double cases[][3] = {{40, 20, 20}, {52, 45, 45}, {65, 55, 55}};
  for (const auto& c : cases) {
    NodeRunner r("type: lack_depth_angles\nparams: { median_window: 1 }");
    r.set("fingers", open.fingers);
    r.set("clusters", open.clusters);
    r.set("depth", open.depth);
    r.step();
    Scene s = render(bent(c[0], c[1], c[2]));
    for (int f = 1; f < kFingers; ++f) s.fingers.finger[f].visible = false;
    r.set("fingers", s.fingers);
    r.set("clusters", FingerClusters{});
    r.set("depth", s.depth);
    r.step();
    const HandAngles a = r.output("angles").get<HandAngles>();
    for (int f = 1; f < kFingers; ++f) {
      EXPECT_NEAR(a.finger[f].base, c[0], 4.0) << "finger " << f << " base " << c[0];
      EXPECT_NEAR(a.finger[f].middle, c[1], 6.0) << "finger " << f << " base " << c[0];
    }
    // Without the memory (a fresh node) hidden fingers keep the thesis' 85/75.
    NodeRunner fresh("type: lack_depth_angles\nparams: { median_window: 1 }");
    fresh.set("fingers", s.fingers);
    fresh.set("depth", s.depth);
    fresh.step();
    const HandAngles h = fresh.output("angles").get<HandAngles>();
    EXPECT_DOUBLE_EQ(h.finger[2].base, 85);
    EXPECT_DOUBLE_EQ(h.finger[2].middle, 75);
  }
}

// The remembered line of a hidden finger comes from frames where the finger is seen extended: a
// bending finger's short chord rotated by 35 degrees (as the tip detector sees a foreshortened
// finger) is not remembered with remember_extension 0.7 and is with 0; the hidden fit along the
// rotated line is then worse (measured: the mean base error over the four fingers).
TEST(LackDepthAngles, HiddenLineFromTheExtendedFinger) {
  const Scene open = render(bent(5, 5, 5));
  const auto mean_error = [&](const std::string& params) {
    NodeRunner r("type: lack_depth_angles\nparams: { median_window: 1" + params + " }");
    r.set("fingers", open.fingers);
    r.set("clusters", open.clusters);
    r.set("depth", open.depth);
    r.step();
    // Bending: the tips seen 12 mm from their joints, the chord rotated by 35 degrees.
    Scene mid = render(bent(40, 36, 36));
    const float k = static_cast<float>(525.0 / mid.fingers.palm.depth_mm);
    for (int f = 1; f < kFingers; ++f) {
      NumberedFinger& g = mid.fingers.finger[f];
      const cv::Point2f d = open.fingers.finger[f].tip - open.fingers.finger[f].joint;
      const float n = std::hypot(d.x, d.y), c = std::cos(0.61f), sn = std::sin(0.61f);
      const cv::Point2f u(d.x / n, d.y / n), rot(c * u.x - sn * u.y, sn * u.x + c * u.y);
      g.visible = true;
      g.joint = open.fingers.finger[f].joint;
      g.tip = g.joint + rot * (12 * k);
    }
    r.set("fingers", mid.fingers);
    r.set("clusters", FingerClusters{});
    r.set("depth", mid.depth);
    r.step();
    Scene s = render(bent(65, 58, 58));
    for (int f = 1; f < kFingers; ++f) s.fingers.finger[f].visible = false;
    r.set("fingers", s.fingers);
    r.set("depth", s.depth);
    r.step();
    const HandAngles a = r.output("angles").get<HandAngles>();
    double sum = 0;
    for (int f = 1; f < kFingers; ++f) sum += std::abs(a.finger[f].base - 65);
    return sum / (kFingers - 1);
  };
  const double kept = mean_error(""), rotated = mean_error(", remember_extension: 0");
  EXPECT_LT(kept, 4.0);
  EXPECT_GT(rotated, kept + 3.0);
  std::printf("hidden base error: remembered from the extended finger %.2f, rotated chord %.2f\n",
              kept, rotated);
}

// The palm plane when folded fingers cover most of the palm disc (the model hand's fist, as in
// lateral_bend's last step): without palm_behind_mm the trimmed fit lies on the fingers (the mid-
// plane, 12 mm behind it, then far in front of the base joints); with it the plane is the palm's,
// the true base joints within 3 mm of the mid-plane. The open hand's plane is unchanged by it.
TEST(LackDepthAngles, PalmPlaneBehindFoldedFingers) {
  const hf::synth::Camera cam;
  hf::synth::HandPose pose;
  pose.R = hf::synth::rotate_camera_axes(hf::synth::palm_facing_camera(), 0, 0, 0);
  pose.t = {-40, 20, 750};
  const hf::synth::HandModel model;
  const DepthAnglesParams p;
  // The base joints' mean signed distance from the mid-plane (the seen plane moved 12 mm back).
  const auto mid_error = [&](const HandAngles& angles, double behind_mm, double* shift) {
    const Scene s = render(angles);
    const PalmCircle& palm = s.fingers.palm;
    const int r = static_cast<int>(palm.radius * 0.8f);
    const int cx = cvRound(palm.center.x), cy = cvRound(palm.center.y);
    std::vector<cv::Vec3d> disc;
    for (int y = cy - r; y <= cy + r; y += 2)
      for (int x = cx - r; x <= cx + r; x += 2) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
        const uint16_t d = s.depth.at<uint16_t>(y, x);
        if (d == 0 || std::abs(d - palm.depth_mm) > 40) continue;
        disc.push_back(
            {(x - p.cx) * d / p.focal_px, (y - p.cy) * d / p.focal_px, static_cast<double>(d)});
      }
    const std::optional<Plane3> pl = fit_palm_plane(disc, behind_mm);
    EXPECT_TRUE(pl.has_value());
    if (!pl) return 1e9;
    const cv::Vec3d mid = pl->point - pl->normal * p.palm_half_thickness_mm;
    const hf::synth::HandSkeleton sk = model.skeleton(angles, pose, 1);
    double sum = 0;
    for (int f = 1; f < kFingers; ++f) {
      const cv::Point3d& j = sk.joints[f][0];
      sum += (cv::Vec3d(j.x, j.y, j.z) - mid).dot(pl->normal);
    }
    if (shift) *shift = pl->point[2];
    return sum / (kFingers - 1);
  };
  const HandAngles fist = bent(90, 84, 86);
  EXPECT_GT(std::abs(mid_error(fist, 0, nullptr)), 10.0);  // the failure the restart addresses
  EXPECT_NEAR(mid_error(fist, p.palm_behind_mm, nullptr), 0.0, 3.0);
  double z_off = 0, z_on = 0;
  const double open_off = mid_error(hf::synth::open_hand(), 0, &z_off);
  const double open_on = mid_error(hf::synth::open_hand(), p.palm_behind_mm, &z_on);
  EXPECT_NEAR(open_on, open_off, 0.1);
  EXPECT_NEAR(z_on, z_off, 0.1);
}

// fit_palm_plane on points: a tilted plane with 60 % of the points 20-35 mm in front of it
// (fingers over the palm): the plane within 0.5 mm and 1 degree with behind_mm 10; fewer than
// 15 % of the points behind (a few outliers) change nothing.
TEST(LackDepthAngles, PalmPlaneRestartOnPoints) {
  const auto plane_z = [](double x, double y) { return 700 + 0.2 * x - 0.1 * y; };
  std::vector<cv::Vec3d> pts;
  cv::RNG rng(7);
  for (int i = 0; i < 600; ++i) {
    const double x = rng.uniform(-30.0, 30.0), y = rng.uniform(-30.0, 30.0);
    const double front = i % 5 < 3 ? rng.uniform(20.0, 35.0) : 0.0;
    pts.push_back({x, y, plane_z(x, y) - front + rng.gaussian(0.5)});
  }
  const auto check = [&](const Plane3& pl, double tol_mm) {
    const cv::Vec3d n_true = cv::normalize(cv::Vec3d(0.2, -0.1, -1));
    EXPECT_GT(pl.normal.dot(n_true), std::cos(1.0 * CV_PI / 180));
    EXPECT_NEAR(pl.point[2], plane_z(0, 0), tol_mm);
  };
  const std::optional<Plane3> off = fit_palm_plane(pts, 0);
  ASSERT_TRUE(off.has_value());
  EXPECT_LT(off->point[2], plane_z(0, 0) - 15);  // on the "fingers"
  const std::optional<Plane3> on = fit_palm_plane(pts, 10);
  ASSERT_TRUE(on.has_value());
  check(*on, 0.5);
  // The plane alone plus 10 % outliers 30 mm behind: no restart, the plane as without.
  std::vector<cv::Vec3d> clean;
  for (int i = 0; i < 500; ++i) {
    const double x = rng.uniform(-30.0, 30.0), y = rng.uniform(-30.0, 30.0);
    clean.push_back({x, y, plane_z(x, y) + (i % 10 == 0 ? 30.0 : rng.gaussian(0.5))});
  }
  const std::optional<Plane3> c0 = fit_palm_plane(clean, 0), c1 = fit_palm_plane(clean, 10);
  ASSERT_TRUE(c0 && c1);
  check(*c1, 0.5);
  EXPECT_NEAR(c1->point[2], c0->point[2], 1e-9);
}

}  // namespace
}  // namespace hf::lack
