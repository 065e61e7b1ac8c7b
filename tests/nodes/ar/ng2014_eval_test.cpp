#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "nodes/ar/hand_pose.hpp"
#include "nodes/eval/ng2014_eval.hpp"
#include "nodes/synth/hand_model.hpp"

namespace hf::eval {
namespace {

// The true palm centre is the centre of the largest circle inscribed in the palm capsules' outline:
// checked against a brute-force search on a 0.5 mm grid (distance to the nearest outside sample).
TEST(Ng2014Eval, TruePalmCentreIsTheInscribedCircleCentre) {
  const synth::HandModel model;
  const cv::Point3d c = palm_centre_model(model);
  synth::HandPose identity;
  identity.t = {0, 0, 0};
  std::vector<synth::Capsule> palm;
  for (const auto& k : model.capsules(synth::open_hand(), identity, 1.0, false))
    if (k.label == synth::kLabelPalm) palm.push_back(k);
  const auto inside = [&](cv::Point2d p) {
    for (const auto& k : palm) {
      const cv::Point2d a(k.a[0], k.a[1]), b(k.b[0], k.b[1]);
      const double s = std::clamp((p - a).dot(b - a) / (b - a).dot(b - a), 0.0, 1.0);
      if (cv::norm(p - (a + s * (b - a))) <= k.r) return true;
    }
    return false;
  };
  std::vector<cv::Point2d> outside;
  for (double x = -70; x <= 70; x += 0.5)
    for (double y = -80; y <= 60; y += 0.5)
      if (!inside({x, y})) outside.emplace_back(x, y);
  const auto clearance = [&](cv::Point2d p) {
    double d = 1e9;
    for (const auto& q : outside) d = std::min(d, cv::norm(p - q));
    return d;
  };
  double best = 0;
  for (double x = -20; x <= 20; x += 1)
    for (double y = -30; y <= 10; y += 1) best = std::max(best, clearance({x, y}));
  EXPECT_NEAR(clearance({c.x, c.y}), best, 1.0);  // as deep inside as the best grid point
  EXPECT_GT(best, 35);                            // the palm is ~83 mm wide
  EXPECT_EQ(c.z, 0);

  // Posed: on the palm surface facing the camera, along the line of sight through the centre.
  synth::GroundTruth t;
  t.pose.R = cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);  // palm towards the camera
  t.pose.t = {10, 20, 400};
  t.hand_scale = 1.1;
  t.angles = synth::open_hand();
  const cv::Point3d o = true_palm_centre(t);
  const cv::Vec3d mid = t.pose.R * (cv::Vec3d(c.x, c.y, c.z) * 1.1) + t.pose.t;
  EXPECT_NEAR(o.x / o.z, mid[0] / mid[2], 1e-9);
  EXPECT_NEAR(o.y / o.z, mid[1] / mid[2], 1e-9);
  EXPECT_GT(mid[2] - o.z, 10 * 1.1);  // in front of the mid-plane by about the capsule radius
  EXPECT_LT(mid[2] - o.z, 13 * 1.1 + 0.5);
}

// A pose off the true hand frame by a known rotation about the hand's own x axis (palm to middle
// tip): rotation_vec_deg is that rotation, about x only, and the rotation error its angle.
TEST(Ng2014Eval, RotationErrorSplitsIntoTheHandAxes) {
  const synth::HandModel model;
  synth::GroundTruth t;
  t.pose.R = cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  t.pose.t = {10, 20, 400};
  t.hand_scale = 1.0;
  t.angles = synth::open_hand();
  const synth::HandSkeleton sk = model.skeleton(t.angles, t.pose, t.hand_scale);
  for (int f = 0; f < synth::kFingers; ++f) t.fingers[f].joints3d = sk.joints[f];
  const cv::Vec3d O(true_palm_centre(t)), X(sk.joints[2][3]), A(sk.joints[0][3]);
  cv::Matx33d R_true;
  ASSERT_TRUE(nodes::hand_axes(O, X, A, R_true));
  for (const int axis : {0, 1, 2}) {
    cv::Vec3d rv(0, 0, 0);
    rv[axis] = 4 * CV_PI / 180;  // 4 degrees about the hand's axis
    cv::Matx33d Rk;
    cv::Rodrigues(rv, Rk);
    HandFramePose pose;
    pose.R = R_true * Rk;
    pose.t = O;
    const cv::Matx34d P1(500, 0, 320, 0, 0, 500, 240, 0, 0, 0, 1, 0);
    const Ng2014Errors e = ng2014_frame_errors(pose, t, cv::Matx33d::eye(), P1, 50);
    ASSERT_TRUE(e.valid);
    EXPECT_NEAR(e.rotation_deg, 4, 1e-6) << axis;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(e.rotation_vec_deg[i], i == axis ? 4 : 0, 1e-6) << axis << ' ' << i;
    EXPECT_NEAR(e.translation_mm, 0, 1e-9);
  }
}

// The whole graph on short sequences (quick): conservative bounds, well above the issue's
// targets, which the full evaluation reports against.
TEST(Ng2014Eval, QuickRunOnSyntheticStereo) {
  ASSERT_TRUE(std::filesystem::exists("graphs/ng2014_stereo_ar.yaml"));
  EvalOptions o;
  o.graph.graph = "graphs/ng2014_stereo_ar.yaml";
  o.quick = true;
  // With HF_NG2014_DUMP the per-frame diagnostics go to a CSV: a header and one line per frame
  // with a pose.
  const std::string dump =
      (std::filesystem::temp_directory_path() / "ng2014_eval_test_dump.csv").string();
  ::setenv("HF_NG2014_DUMP", dump.c_str(), 1);
  const Metrics m = ng2014_evaluate(o);
  ::unsetenv("HF_NG2014_DUMP");
  {
    std::ifstream in(dump);
    ASSERT_TRUE(in.good()) << dump;
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("frame,z_true,t_err,", 0), 0u) << line;
    EXPECT_NE(line.find(",cube_px_rot,cube_px_origin,rot_x_deg,rot_y_deg,rot_z_deg"),
              std::string::npos)
        << line;
    const auto columns = std::count(line.begin(), line.end(), ',');
    EXPECT_EQ(columns, 28);
    int lines = 0;
    while (std::getline(in, line)) {
      ++lines;
      EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
    }
    ASSERT_TRUE(m.count("pose_translation_error_mm.median"));
    EXPECT_EQ(std::to_string(lines) + " frames with a pose",
              m.at("pose_translation_error_mm.median").note);
    std::filesystem::remove(dump);
  }
  for (const char* k :
       {"pose_translation_error_mm.median", "pose_rotation_error_deg.median",
        "palm_middle_distance_error_mm.median", "cube_reprojection_error_px.median",
        "detection_rate.palm_pose", "false_hand_rate.no_hand", "false_hand_rate.distractors"})
    ASSERT_TRUE(m.count(k)) << k;
  EXPECT_GE(m.at("detection_rate.palm_pose").value, 0.4);
  EXPECT_LE(m.at("pose_translation_error_mm.median").value, 15);
  EXPECT_LE(m.at("pose_rotation_error_deg.median").value, 15);
  EXPECT_LE(m.at("palm_middle_distance_error_mm.median").value, 10);
  EXPECT_LE(m.at("cube_reprojection_error_px.median").value, 25);
  EXPECT_EQ(m.at("false_hand_rate.no_hand").value, 0);
  EXPECT_EQ(m.at("false_hand_rate.distractors").value, 0);
}

}  // namespace
}  // namespace hf::eval
