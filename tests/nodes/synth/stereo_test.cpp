#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/sensors.hpp"

namespace hf::synth {
namespace {

cv::Point2d rectify(const cv::Point2d& p, const cv::Mat& M, const cv::Mat& D, const cv::Mat& R,
                    const cv::Mat& P) {
  std::vector<cv::Point2d> in{p}, out;
  cv::undistortPoints(in, out, M, D, R, P,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-9));
  return out[0];
}

// After rectification with the rig file (cv::stereoRectify's R1 R2 P1 P2 + remap), the disparity of
// the palm centre measured in the images by matching a patch of the palm along the row equals
// f*B/Z within 0.5 px, at 300 and at 400 mm.
TEST(SyntheticStereo, RectifiedPalmDisparityIsFBOverZ) {
  StereoConfig c;
  c.sequence = "palm_pose";
  const StereoSensor s(c);
  const std::string path =
      (std::filesystem::temp_directory_path() / "handflow_synth_rig.yml").string();
  write_stereo_rig(s.rig(), path);
  const StereoRig rig = read_stereo_rig(path);
  cv::Mat m1x, m1y, m2x, m2y;
  cv::initUndistortRectifyMap(rig.M1, rig.D1, rig.R1, rig.P1, rig.size, CV_32FC1, m1x, m1y);
  cv::initUndistortRectifyMap(rig.M2, rig.D2, rig.R2, rig.P2, rig.size, CV_32FC1, m2x, m2y);
  const double f = rig.P1.at<double>(0, 0);
  const double B = -rig.P2.at<double>(0, 3) / rig.P2.at<double>(0, 0);
  EXPECT_NEAR(B, 60.0, 0.05);
  int checked = 0;
  for (int64_t n : {20, 90}) {  // held at 300 mm, then at 400 mm
    const SensorFrame fr = s.render(n);
    const GroundTruth& g = fr.truth;
    cv::Mat L, R, gl, gr;
    cv::remap(fr.color, L, m1x, m1y, cv::INTER_LINEAR);
    cv::remap(fr.right, R, m2x, m2y, cv::INTER_LINEAR);
    cv::cvtColor(L, gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(R, gr, cv::COLOR_BGR2GRAY);
    // Match the skin texture, not the shading: the smooth shading and the specular highlight
    // depend on the viewpoint and would bias the match (as they do with real cameras).
    for (cv::Mat* g : {&gl, &gr}) {
      cv::Mat f, low;
      g->convertTo(f, CV_32F);
      cv::GaussianBlur(f, low, cv::Size(0, 0), 2.0);
      *g = f - low;
    }
    const cv::Point2d pl = rectify(g.palm_center2d, rig.M1, rig.D1, rig.R1, rig.P1);
    const cv::Point2d pr = rectify(g.palm_center2d_right, rig.M2, rig.D2, rig.R2, rig.P2);
    const cv::Mat R1 = rig.R1;
    const cv::Mat X =
        R1 * (cv::Mat_<double>(3, 1) << g.palm_center3d.x, g.palm_center3d.y, g.palm_center3d.z);
    const double expected = f * B / X.at<double>(2);
    EXPECT_NEAR(pl.y, pr.y, 0.05);             // rows aligned
    EXPECT_NEAR(pl.x - pr.x, expected, 0.05);  // the truth itself is consistent
    // Match a 21x21 patch of the palm (about 1 cm, where the palm's curvature changes the depth by
    // well under a millimetre) along the rectified row.
    const int h = 10;
    const cv::Rect tpl(cvRound(pl.x) - h, cvRound(pl.y) - h, 2 * h + 1, 2 * h + 1);
    const int x0 = cvRound(pl.x - expected) - 30;
    const cv::Rect strip(x0 - h, tpl.y, 2 * h + 1 + 60, 2 * h + 1);
    cv::Mat score;
    cv::matchTemplate(gr(strip), gl(tpl), score, cv::TM_CCOEFF_NORMED);
    cv::Point best;
    cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
    double sub = 0;
    if (best.x > 0 && best.x < score.cols - 1) {
      const float a = score.at<float>(0, best.x - 1), b = score.at<float>(0, best.x),
                  cc = score.at<float>(0, best.x + 1);
      sub = 0.5 * (a - cc) / (a - 2 * b + cc);
    }
    const double xr = x0 + best.x + sub + (pl.x - cvRound(pl.x));
    EXPECT_NEAR(pl.x - xr, expected, 0.5) << "frame " << n << " Z " << X.at<double>(2);
    std::printf("palm at Z %.1f mm: disparity %.3f px measured, f*B/Z %.3f px\n", X.at<double>(2),
                pl.x - xr, expected);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

// distort -> undistort round-trips within 0.5 px over the whole image, for both cameras.
TEST(SyntheticStereo, DistortUndistortRoundTrip) {
  const StereoRig rig = make_stereo_rig(60);
  for (int cam = 0; cam < 2; ++cam) {
    const cv::Mat& M = cam ? rig.M2 : rig.M1;
    const cv::Mat& D = cam ? rig.D2 : rig.D1;
    const cv::Matx33d K(reinterpret_cast<const double*>(M.data));
    double worst = 0;
    int inside = 0;
    for (double x = -250; x <= 250; x += 25) {
      for (double y = -190; y <= 190; y += 19) {
        const cv::Point3d p(x, y, 500);
        const cv::Point2d d = project_distorted(K, D, p);
        if (d.x < 0 || d.y < 0 || d.x > 639 || d.y > 479) continue;
        ++inside;
        std::vector<cv::Point2d> in{d}, out;
        cv::undistortPoints(in, out, M, D, cv::noArray(), M);
        const cv::Point2d ideal(K(0, 0) * x / 500 + K(0, 2), K(1, 1) * y / 500 + K(1, 2));
        worst = std::max(worst, cv::norm(out[0] - ideal));
      }
    }
    EXPECT_GT(inside, 200);
    EXPECT_LT(worst, 0.5) << "camera " << cam;
  }
}

// The distorted images agree with the distorted ground truth: visible fingertips lie on the left
// and the right silhouettes.
TEST(SyntheticStereo, FingertipsLieOnBothSilhouettes) {
  StereoConfig c;
  c.sequence = "palm_pose";
  const StereoSensor s(c);
  int checked = 0;
  for (int64_t n = 0; n < s.frames(); n += 25) {
    const SensorFrame f = s.render(n);
    for (const FingerTruth& ft : f.truth.fingers) {
      if (ft.visible_pixels < 100) continue;
      for (int view = 0; view < 2; ++view) {
        const cv::Mat& mask = view ? f.mask_right : f.mask;
        const cv::Point2d p = view ? ft.joints2d_right[3] : ft.joints2d[3];
        bool hit = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = cvRound(p.x) + dx, v = cvRound(p.y) + dy;
            if (u >= 0 && v >= 0 && u < 640 && v < 480 && mask.at<uint8_t>(v, u)) hit = true;
          }
        EXPECT_TRUE(hit) << "frame " << n << " view " << view << " at " << p;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(SyntheticStereo, NodeWritesTheRigFile) {
  NodeRunner r("type: synthetic_stereo\nparams: { frames: 1, calibration_out: rig/stereo.yml }");
  ASSERT_TRUE(r.step());
  const auto path = r.out_dir() / "rig" / "stereo.yml";
  ASSERT_TRUE(std::filesystem::exists(path));
  cv::FileStorage fs(path.string(), cv::FileStorage::READ);
  for (const char* key : {"M1", "D1", "M2", "D2", "R", "T", "E", "F", "R1", "R2", "P1", "P2", "Q",
                          "image_width", "image_height"})
    EXPECT_FALSE(fs[key].empty()) << key;
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
  const cv::Mat& left = r.output("left").get<cv::Mat>();
  const cv::Mat& right = r.output("right").get<cv::Mat>();
  EXPECT_EQ(left.size(), cv::Size(640, 480));
  EXPECT_EQ(right.type(), CV_8UC3);
  EXPECT_TRUE(r.output("truth").get<GroundTruth>().stereo);
  // Both views' true silhouettes: the hand, seen from the two cameras (the right one shifted by
  // the disparity, so they differ).
  const cv::Mat& mask = r.output("mask").get<cv::Mat>();
  const cv::Mat& mask_right = r.output("mask_right").get<cv::Mat>();
  ASSERT_EQ(mask_right.type(), CV_8UC1);
  ASSERT_EQ(mask_right.size(), cv::Size(640, 480));
  EXPECT_GT(cv::countNonZero(mask_right), 5000);
  EXPECT_GT(cv::countNonZero(mask != mask_right), 1000);
}

}  // namespace
}  // namespace hf::synth
