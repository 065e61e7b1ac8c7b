// calibrate_camera on synthetic board views with known intrinsics and poses: what the node says
// it does not know (1-sigma intrinsics, board tilts, warnings) against the ground truth and
// against cv::calibrateCamera (the extended overload) run directly on the same corners.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <tuple>

#include "core/node_runner.hpp"
#include "nodes/calib/calib_types.hpp"
#include "nodes/calib/calibrate_camera.hpp"

namespace hf {
namespace {

namespace fs = std::filesystem;

constexpr int kCols = 9, kRows = 6;
constexpr double kSquareMm = 25;
const cv::Size kImage(800, 600);
constexpr double kNoisePx = 0.2;  // corner noise, 1 sigma (the real ESP32 views: RMS 0.26 px)

cv::Matx33d true_camera_matrix() {
  return {560, 0, 400, 0, 560, 300, 0, 0, 1};
}
std::vector<double> true_distortion() {
  return {-0.08, 0.03, 0.001, -0.0005, 0};
}

std::vector<cv::Point3f> board_points() {
  std::vector<cv::Point3f> b;
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c)
      b.emplace_back(static_cast<float>(c * kSquareMm), static_cast<float>(r * kSquareMm), 0.f);
  return b;
}

struct SyntheticViews {
  std::vector<ChessboardCorners> views;
  std::vector<double> true_tilt_deg;
};

// `n` views whose board is tilted tilt_lo..tilt_hi degrees about an in-plane axis that turns
// round the circle from view to view (so the tilts go in every direction), rotated in its plane
// by up to 30 degrees, 450-650 mm away and off centre, all corners inside the image, plus
// Gaussian noise of kNoisePx (fixed seed).
// `noise_seed` draws the noise alone: the same `seed` with another noise_seed gives the same poses.
SyntheticViews make_views(double tilt_lo, double tilt_hi, int n, uint64_t seed,
                          uint64_t noise_seed = 0) {
  cv::RNG rng(seed), noise(seed * 7919 + noise_seed);
  const auto board = board_points();
  const cv::Point3d centre(0.5 * (kCols - 1) * kSquareMm, 0.5 * (kRows - 1) * kSquareMm, 0);
  SyntheticViews s;
  while (static_cast<int>(s.views.size()) < n) {
    const int i = static_cast<int>(s.views.size());
    const double tilt = rng.uniform(tilt_lo, tilt_hi) * CV_PI / 180;
    const double axis_dir = 2 * CV_PI * i / n + rng.uniform(-0.3, 0.3);
    const double spin = rng.uniform(-30.0, 30.0) * CV_PI / 180;
    cv::Matx33d tilt_r, spin_r;
    cv::Rodrigues(cv::Vec3d(std::cos(axis_dir), std::sin(axis_dir), 0) * tilt, tilt_r);
    cv::Rodrigues(cv::Vec3d(0, 0, spin), spin_r);
    const cv::Matx33d R = tilt_r * spin_r;
    const cv::Vec3d at(rng.uniform(-120.0, 120.0), rng.uniform(-90.0, 90.0),
                       rng.uniform(450.0, 650.0));
    const cv::Vec3d t = at - R * cv::Vec3d(centre.x, centre.y, centre.z);
    cv::Vec3d rvec;
    cv::Rodrigues(R, rvec);
    std::vector<cv::Point2f> px;
    cv::projectPoints(board, rvec, t, true_camera_matrix(), true_distortion(), px);
    bool inside = true;
    for (const auto& p : px)
      inside =
          inside && p.x >= 10 && p.y >= 10 && p.x < kImage.width - 10 && p.y < kImage.height - 10;
    if (!inside) continue;
    for (auto& p : px) {
      p.x += static_cast<float>(noise.gaussian(kNoisePx));
      p.y += static_cast<float>(noise.gaussian(kNoisePx));
    }
    ChessboardCorners c;
    c.name = cv::format("view%02d", i);
    c.image_size = kImage;
    c.found_left = true;
    c.left = px;
    s.views.push_back(c);
    s.true_tilt_deg.push_back(tilt * 180 / CV_PI);
  }
  return s;
}

fs::path fresh_dir(const std::string& name) {
  // The pid: two test runs at once (CI and a developer's) must not share a folder.
  const fs::path d = fs::temp_directory_path() /
                     ("handflow-calibrate-camera-test-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Every view through the node, then close() (which calibrates and writes dir/calib.yml).
nodes::CalibrationResult run_node(const SyntheticViews& s, const fs::path& dir) {
  NodeRunner calib(
      "id: calibrate\ntype: calibrate_camera\nparams: { path: calib.yml, cols: 9, rows: 6, "
      "square_mm: 25 }");
  calib.set_out_dir(dir);
  for (const auto& v : s.views) {
    calib.set("corners", v);
    calib.step();
  }
  calib.close();
  return dynamic_cast<const nodes::CalibrateCamera&>(calib.node()).result();
}

bool any_contains(const std::vector<std::string>& warnings, const std::string& what) {
  for (const auto& w : warnings)
    if (w.find(what) != std::string::npos) return true;
  return false;
}

// The YAML has the new keys with the right sizes, and they agree with result().
void expect_yaml_matches(const fs::path& path, const nodes::CalibrationResult& r, int views) {
  cv::FileStorage f(path.string(), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  cv::Mat D;
  f["distortion_coefficients"] >> D;
  std::vector<double> k_std, d_std, m1_std, k_std_cv, d_std_cv;
  f["camera_matrix_std"] >> k_std;
  f["distortion_std"] >> d_std;
  f["M1_std"] >> m1_std;
  f["M1_std_opencv"] >> k_std_cv;
  f["D1_std_opencv"] >> d_std_cv;
  ASSERT_EQ(k_std.size(), 4u);
  EXPECT_EQ(m1_std, k_std);
  EXPECT_EQ(d_std.size(), D.total());
  EXPECT_EQ(k_std_cv.size(), 4u);
  EXPECT_EQ(d_std_cv.size(), D.total());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(k_std[i], r.left.camera_matrix_std[i], 1e-12);
  ASSERT_EQ(static_cast<int>(f["per_view"].size()), views);
  for (const auto& e : f["per_view"]) {
    ASSERT_FALSE(e["tilt_deg"].empty());
    EXPECT_NEAR(static_cast<double>(e["tilt_deg"]),
                r.left.tilt_deg.at(static_cast<std::string>(e["name"])), 1e-12);
  }
  const cv::FileNode w = f["warnings"];
  ASSERT_TRUE(w.isSeq());
  ASSERT_EQ(w.size(), r.warnings.size());
  for (size_t i = 0; i < r.warnings.size(); ++i)
    EXPECT_EQ(static_cast<std::string>(w[static_cast<int>(i)]), r.warnings[i]);
}

TEST(CalibrateCameraStd, NearlyFrontoParallelViewsWarnAboutFocalLengthAndTilt) {
  const SyntheticViews s = make_views(0.5, 3.0, 20, 21);
  const fs::path dir = fresh_dir("flat");
  const auto r = run_node(s, dir);
  ASSERT_EQ(r.used, 20);
  EXPECT_LE(r.rms, 2 * kNoisePx);
  // Largest tilt: the truth's (3 degrees) give or take what a wrong focal length shifts it by
  // (see the oracle test); the warning gives it.
  double hi = 0;
  for (const auto& [n, t] : r.left.tilt_deg) hi = std::max(hi, t);
  EXPECT_LE(hi, 4.0);
  EXPECT_TRUE(any_contains(r.warnings, "focal length poorly constrained: fx = "))
      << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(any_contains(r.warnings, "all views nearly fronto-parallel"))
      << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(any_contains(r.warnings, cv::format("-%.1f degrees", hi)))
      << ::testing::PrintToString(r.warnings);
  EXPECT_GT(r.left.camera_matrix_std[0], nodes::kMaxFocalStdRatio * 560);
  // fx is far off the truth, and the sigma says so: the error is within 3 sigma.
  EXPECT_LT(std::abs(r.left.camera_matrix(0, 0) - 560), 3 * r.left.camera_matrix_std[0]);
  expect_yaml_matches(dir / "calib.yml", r, 20);
}

TEST(CalibrateCameraStd, TiltedViewsGiveNoWarningAndFxWithinOnePercent) {
  const SyntheticViews s = make_views(20, 40, 20, 22);
  const fs::path dir = fresh_dir("tilted");
  const auto r = run_node(s, dir);
  ASSERT_EQ(r.used, 20);
  EXPECT_TRUE(r.warnings.empty()) << ::testing::PrintToString(r.warnings);
  const cv::Matx33d K = true_camera_matrix();
  EXPECT_NEAR(r.left.camera_matrix(0, 0), K(0, 0), 0.01 * K(0, 0));
  EXPECT_NEAR(r.left.camera_matrix(1, 1), K(1, 1), 0.01 * K(1, 1));
  // The sigma is honest: the error is within 4 sigma.
  EXPECT_LT(std::abs(r.left.camera_matrix(0, 0) - K(0, 0)), 4 * r.left.camera_matrix_std[0]);
  EXPECT_LT(r.left.camera_matrix_std[0], nodes::kMaxFocalStdRatio * K(0, 0));
  expect_yaml_matches(dir / "calib.yml", r, 20);
}

// Against OpenCV on the same corners (flags 0 and criteria COUNT+EPS 100 / 1e-6, as the node):
// - opencv_*_std are calibrateCameraExtended's stdDeviationsIntrinsics, to 1e-9 relative;
// - camera_matrix_std / distortion_std (the node's own covariance, scaled before inversion) are
//   OpenCV 4.6's times sqrt((N - p) / (2N - p)) (N points, p parameters: OpenCV 4.6 divides the
//   squared error by N - p, not by the 2N - p coordinates minus parameters of Hartley &
//   Zisserman 5.1.3, as OpenCV 4.7 does), to 2%, on these well-conditioned synthetic views;
// - tilts are acos|R(2,2)| of OpenCV's rvecs, computed here, to 1e-9 degrees, and near the true
//   tilt: within 0.5 degrees for the tilted views, 1.5 degrees for the nearly fronto-parallel
//   ones (there fx has a sigma of ~15%, and a wrong fx tilts the fitted boards too; measured:
//   0.41 and 0.36 degrees at most).
TEST(CalibrateCameraStd, SigmasAndTiltsMatchDirectOpenCv) {
  for (const auto& [lo, hi, seed, tilt_tol] :
       {std::tuple{0.5, 3.0, 21, 1.5}, std::tuple{20.0, 40.0, 22, 0.5}}) {
    const SyntheticViews s = make_views(lo, hi, 20, seed);
    const auto r = run_node(s, fresh_dir("oracle"));
    std::vector<std::vector<cv::Point3f>> obj(s.views.size(), board_points());
    std::vector<std::vector<cv::Point2f>> pts;
    for (const auto& v : s.views) pts.push_back(v.left);
    cv::Mat K, D, std_in, std_ex, errors;
    std::vector<cv::Mat> rvecs, tvecs;
    const double rms = cv::calibrateCamera(
        obj, pts, kImage, K, D, rvecs, tvecs, std_in, std_ex, errors, 0,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
    EXPECT_NEAR(r.rms, rms, 1e-9);
    ASSERT_EQ(r.left.camera_matrix_std.size(), 4u);
    ASSERT_EQ(r.left.distortion_std.size(), D.total());
    ASSERT_EQ(r.left.opencv_camera_matrix_std.size(), 4u);
    ASSERT_EQ(r.left.opencv_distortion_std.size(), D.total());
    const int n_in = 4 + static_cast<int>(D.total());
    const double points = static_cast<double>(s.views.size() * board_points().size());
    const double params = n_in + 6.0 * s.views.size();
    const double denominator = std::sqrt((points - params) / (2 * points - params));
    for (int i = 0; i < n_in; ++i) {
      const double cv_std = std_in.at<double>(i);
      const double own = i < 4 ? r.left.camera_matrix_std[i] : r.left.distortion_std[i - 4];
      const double cv_node =
          i < 4 ? r.left.opencv_camera_matrix_std[i] : r.left.opencv_distortion_std[i - 4];
      EXPECT_NEAR(cv_node, cv_std, 1e-9 * cv_std) << "parameter " << i;
      EXPECT_NEAR(own, cv_std * denominator, 0.02 * cv_std * denominator) << "parameter " << i;
    }
    double worst = 0;  // largest |fitted tilt - true tilt| (degrees)
    for (size_t i = 0; i < s.views.size(); ++i) {
      cv::Mat R;
      cv::Rodrigues(rvecs[i], R);
      const double tilt = std::acos(std::abs(R.at<double>(2, 2))) * 180 / CV_PI;
      EXPECT_NEAR(r.left.tilt_deg.at(s.views[i].name), tilt, 1e-9) << s.views[i].name;
      worst = std::max(worst, std::abs(tilt - s.true_tilt_deg[i]));
    }
    EXPECT_LT(worst, tilt_tol) << "views tilted " << lo << "-" << hi << " degrees";
    std::printf("views tilted %.1f-%.1f degrees: fitted tilts within %.2f degrees of the truth\n",
                lo, hi, worst);
  }
}

// The sigma means what it says: over 40 noise draws on the same 20 tilted poses, the spread of
// the fitted fx and cx matches the predicted sigma (the mean of the node's camera_matrix_std) to
// within 30% (the sampling error of a standard deviation from 40 draws is ~11%).
TEST(CalibrateCameraStd, PredictedSigmaMatchesTheSpreadOverNoiseDraws) {
  constexpr int kDraws = 40;
  std::vector<double> fx, cx;
  double predicted_fx = 0, predicted_cx = 0;
  for (int d = 0; d < kDraws; ++d) {
    const auto r =
        run_node(make_views(20, 40, 20, 22, static_cast<uint64_t>(d + 1)), fresh_dir("draws"));
    fx.push_back(r.left.camera_matrix(0, 0));
    cx.push_back(r.left.camera_matrix(0, 2));
    predicted_fx += r.left.camera_matrix_std[0] / kDraws;
    predicted_cx += r.left.camera_matrix_std[2] / kDraws;
  }
  cv::Scalar mean_fx, spread_fx, mean_cx, spread_cx;
  cv::meanStdDev(fx, mean_fx, spread_fx);
  cv::meanStdDev(cx, mean_cx, spread_cx);
  std::printf("fx: predicted sigma %.3f px, spread %.3f px; cx: %.3f, %.3f px\n", predicted_fx,
              spread_fx[0], predicted_cx, spread_cx[0]);
  EXPECT_NEAR(spread_fx[0], predicted_fx, 0.3 * predicted_fx);
  EXPECT_NEAR(spread_cx[0], predicted_cx, 0.3 * predicted_cx);
  EXPECT_NEAR(mean_fx[0], 560, 4 * predicted_fx / std::sqrt(kDraws));
}

// Each threshold on both sides of its boundary, so a threshold not applied (or applied to the
// wrong value) fails here even where the synthetic calibrations above are far from it.
TEST(CalibrateCameraStd, WarningThresholdsAreAppliedAtTheirBoundaries) {
  nodes::CameraFit fit;
  fit.camera_matrix = {500, 0, 400, 0, 520, 300, 0, 0, 1};
  const auto set = [&](double fx_ratio, double fy_ratio, double cx_ratio, double cy_ratio,
                       double max_tilt) {
    fit.camera_matrix_std = {fx_ratio * 500, fy_ratio * 520, cx_ratio * kImage.width,
                             cy_ratio * kImage.height};
    fit.tilt_deg = {{"a", 1.5}, {"b", max_tilt}};
    return nodes::calibration_warnings(fit, kImage);
  };
  const double f = nodes::kMaxFocalStdRatio, c = nodes::kMaxPrincipalStdRatio,
               t = nodes::kMinMaxTiltDeg;
  EXPECT_DOUBLE_EQ(f, 0.02);
  EXPECT_DOUBLE_EQ(c, 0.05);
  EXPECT_DOUBLE_EQ(t, 10);
  EXPECT_TRUE(set(0.99 * f, 0.99 * f, 0.99 * c, 0.99 * c, 1.01 * t).empty());

  auto w = set(1.01 * f, 0.99 * f, 0.99 * c, 0.99 * c, 1.01 * t);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "focal length poorly constrained: fx = 500.0 \u00b1 10.1 px (2.0%); tilt the board "
            "20-40 degrees in several views, in different directions");
  w = set(0.99 * f, 1.01 * f, 0.99 * c, 0.99 * c, 1.01 * t);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("fy = 520.0 \u00b1 10.5 px"), std::string::npos) << w[0];
  EXPECT_EQ(w[0].find("fx ="), std::string::npos) << w[0];

  w = set(0.99 * f, 0.99 * f, 0.99 * c, 0.99 * c, 0.99 * t);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "all views nearly fronto-parallel: the boards tilt 1.5-9.9 degrees from the image "
            "plane (none 10 or more), too little to separate the focal length from the distance "
            "to the board; tilt the board 20-40 degrees in several views");

  w = set(0.99 * f, 0.99 * f, 1.02 * c, 0.99 * c, 1.01 * t);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("principal point poorly constrained: cx = 400.0 \u00b1 40.8 px (5.1% of "
                      "the image width)"),
            std::string::npos)
      << w[0];
  w = set(0.99 * f, 0.99 * f, 0.99 * c, 1.02 * c, 1.01 * t);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("cy = 300.0 \u00b1 30.6 px (5.1% of the image height)"), std::string::npos)
      << w[0];

  // All at once: three warnings, the stereo prefix on each.
  fit.camera_matrix_std = {0.1 * 500, 0.1 * 520, 0.1 * 800, 0.1 * 600};
  fit.tilt_deg = {{"a", 2.0}};
  w = nodes::calibration_warnings(fit, kImage, "right camera");
  ASSERT_EQ(w.size(), 3u);
  for (const auto& s : w) EXPECT_EQ(s.rfind("right camera: ", 0), 0u) << s;
}

TEST(CalibrateCameraStd, BoardTiltOfKnownRotations) {
  EXPECT_NEAR(nodes::board_tilt_deg(cv::Mat(cv::Vec3d(0, 0, 0))), 0, 1e-12);
  EXPECT_NEAR(nodes::board_tilt_deg(cv::Mat(cv::Vec3d(0, 0, 1.2))), 0, 1e-6);  // in-plane spin
  EXPECT_NEAR(nodes::board_tilt_deg(cv::Mat(cv::Vec3d(30 * CV_PI / 180, 0, 0))), 30, 1e-9);
  EXPECT_NEAR(nodes::board_tilt_deg(cv::Mat(cv::Vec3d(0, -25 * CV_PI / 180, 0))), 25, 1e-9);
  // A board facing the other way (z axis towards the camera) tilts as little.
  EXPECT_NEAR(nodes::board_tilt_deg(cv::Mat(cv::Vec3d(CV_PI - 0.1, 0, 0))), 0.1 * 180 / CV_PI,
              1e-9);
}

}  // namespace
}  // namespace hf
