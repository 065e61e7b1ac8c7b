#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/ar/hand_pose.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/synth/stereo_rig.hpp"

namespace hf {
namespace {

namespace fs = std::filesystem;

fs::path rig_dir(const synth::StereoRig& rig) {
  const fs::path d = fs::temp_directory_path() / "handflow-ar-test";
  fs::create_directories(d);
  synth::write_stereo_rig(rig, (d / "rig.yml").string());
  return d;
}

// A known frame: the hand axes are the columns of R_true, the origin t; the middle tip lies on
// the x-axis and the thumb in the xy-plane on the +y side, so the paper's construction must give
// back exactly R_true and t.
TEST(HandPose, KnownFrameGivesKnownPoseAndEq3EqualsTheAxes) {
  const synth::StereoRig rig = synth::make_stereo_rig(60);
  const fs::path d = rig_dir(rig);
  for (const cv::Vec3d& rv : {cv::Vec3d(0.2, -0.4, 2.9), cv::Vec3d(2.5, 0.3, -0.2),
                              cv::Vec3d(0.0, 0.0, 0.0), cv::Vec3d(-0.5, 1.2, 0.4)}) {
    cv::Matx33d R_true;
    cv::Rodrigues(rv, R_true);
    const cv::Vec3d t(12, -30, 380);
    HandFeatures3D pts;
    pts.palm = cv::Point3d(t);
    pts.middle = cv::Point3d(t + R_true * cv::Vec3d(100, 0, 0));
    pts.thumb = cv::Point3d(t + R_true * cv::Vec3d(55, 70, 0));
    NodeRunner r("type: hand_pose\nparams: { calibration: rig.yml, cube_mm: 50, axes_mm: 100 }");
    r.set_out_dir(d);
    r.set("points", pts);
    r.step();
    const auto* p = r.get<HandFramePose>("pose");
    ASSERT_NE(p, nullptr);
    EXPECT_LT(cv::norm(p->R - R_true, cv::NORM_INF), 1e-12) << rv;
    EXPECT_LT(cv::norm(p->t - t), 1e-12);
    EXPECT_LT(p->eq3_residual, 1e-12);
    EXPECT_NEAR(p->palm_middle_mm, 100, 1e-9);
    // Eq. (3) itself: Rz(varphi) Ry(theta) Rx(phi) brings the hand axes onto the camera axes.
    const double k = CV_PI / 180;
    const cv::Matx33d M =
        nodes::rot_z(p->varphi * k) * nodes::rot_y(p->theta * k) * nodes::rot_x(p->phi * k);
    EXPECT_LT(cv::norm(M * R_true - cv::Matx33d::eye(), cv::NORM_INF), 1e-12);

    // The cube as cv::projectPoints draws it with the rectified left camera.
    std::vector<cv::Point3d> corners;
    for (const auto& c : nodes::cube_corners(50)) corners.emplace_back(c);
    cv::Vec3d rvec;
    cv::Rodrigues(R_true, rvec);
    std::vector<cv::Point2d> want;
    cv::projectPoints(corners, rvec, t, rig.P1.colRange(0, 3), cv::noArray(), want);
    for (int i = 0; i < 8; ++i) EXPECT_LT(cv::norm(p->cube2d[i] - want[i]), 1e-6) << i;
  }
}

TEST(HandPose, DegenerateOrEmptyPointsGiveNoPose) {
  const fs::path d = rig_dir(synth::make_stereo_rig(60));
  NodeRunner r("type: hand_pose\nparams: { calibration: rig.yml }");
  r.set_out_dir(d);
  HandFeatures3D collinear;
  collinear.palm = {0, 0, 300};
  collinear.middle = {0, -100, 300};
  collinear.thumb = {0, -50, 300};
  r.set("points", collinear);
  r.step();
  EXPECT_TRUE(r.output("pose").empty());
  r.step();
  EXPECT_TRUE(r.output("pose").empty());
}

TEST(ArRender, DrawsOnlyWithAPoseAndChecksTheImage) {
  NodeRunner r("type: ar_render");
  const cv::Mat img(480, 640, CV_8UC3, cv::Scalar::all(40));
  r.set("image", img);
  r.step();
  EXPECT_EQ(cv::norm(r.output("image").get<cv::Mat>(), img, cv::NORM_INF), 0);

  HandFramePose p;
  const cv::Point2d c(320, 240);
  for (int i = 0; i < 8; ++i)
    p.cube2d[i] = c + cv::Point2d(i % 4 == 1 || i % 4 == 2 ? 40 : -40, i % 4 >= 2 ? 40 : -40) +
                  cv::Point2d(0, i >= 4 ? -30 : 0);
  p.axes2d = {c, c + cv::Point2d(100, 0), c + cv::Point2d(0, 100), c + cv::Point2d(30, -30)};
  r.set("image", img);
  r.set("pose", p);
  r.step();
  const cv::Mat& out = r.output("image").get<cv::Mat>();
  EXPECT_NE(out.at<cv::Vec3b>(200, 300), img.at<cv::Vec3b>(200, 300));  // on the cube's edge
  const cv::Vec3b x_axis = out.at<cv::Vec3b>(240, 380);
  EXPECT_GT(x_axis[2], 150);  // red
  EXPECT_EQ(out.at<cv::Vec3b>(20, 20), img.at<cv::Vec3b>(20, 20));
  EXPECT_EQ(cv::norm(img, cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(40)), cv::NORM_INF), 0);

  r.set("image", cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
  EXPECT_THROW(r.step(), RuntimeError);
}

}  // namespace
}  // namespace hf
