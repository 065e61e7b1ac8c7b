#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/calib/calib_types.hpp"
#include "nodes/calib/calibrate_camera.hpp"
#include "nodes/synth/stereo_rig.hpp"
#include "tests/common/test_data.hpp"

namespace hf {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("handflow-calib-test-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs source -> corners -> calibrate_camera over every view the source emits.
struct Chain {
  NodeRunner src, corners, calib;
  Chain(const std::string& src_yaml, const fs::path& out)
      : src(src_yaml),
        corners("type: chessboard_corners\nparams: { cols: 9, rows: 6 }"),
        calib(
            "type: calibrate_camera\nparams: { path: calib.yml, cols: 9, rows: 6, square_mm: 25 "
            "}") {
    calib.set_out_dir(out);
  }
  int run() {
    int n = 0;
    while (src.step()) {
      corners.set("left", src.output("left"));
      corners.set("right", src.output("right"));
      corners.set("name", src.output("name"));
      corners.step();
      calib.set("corners", corners.output("corners"));
      calib.step();
      if (const auto* c = corners.get<ChessboardCorners>("corners"))
        if (c->usable()) seen.push_back(*c);
      ++n;
    }
    calib.close();
    return n;
  }
  const nodes::CalibrateCamera& node() {
    return dynamic_cast<const nodes::CalibrateCamera&>(calib.node());
  }
  std::vector<ChessboardCorners> seen;  // the usable views calibrate_camera was given
};

// OpenCV's own calibration on the corners calibrate_camera was given: calibrateCamera per camera
// (flags 0), then for a pair stereoCalibrate from those intrinsics, as OpenCV's stereo_calib
// sample does, with the 9x6 board of 25 mm squares.
struct Direct {
  cv::Mat M1, D1, M2, D2, R, T;
  double rms_left = 0, rms_right = 0, rms = 0;
};
Direct direct_opencv(const std::vector<ChessboardCorners>& views) {
  std::vector<cv::Point3f> board;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) board.emplace_back(c * 25.f, r * 25.f, 0.f);
  std::vector<std::vector<cv::Point3f>> obj(views.size(), board);
  std::vector<std::vector<cv::Point2f>> l, r;
  for (const auto& v : views) l.push_back(v.left), r.push_back(v.right);
  const cv::Size size = views.at(0).image_size;
  const cv::TermCriteria crit(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6);
  Direct d;
  std::vector<cv::Mat> rv, tv;
  d.rms_left = cv::calibrateCamera(obj, l, size, d.M1, d.D1, rv, tv, 0, crit);
  d.rms = d.rms_left;
  if (!views[0].stereo) return d;
  d.rms_right = cv::calibrateCamera(obj, r, size, d.M2, d.D2, rv, tv, 0, crit);
  cv::Mat E, F;
  d.rms = cv::stereoCalibrate(obj, l, r, d.M1, d.D1, d.M2, d.D2, size, d.R, d.T, E, F,
                              cv::CALIB_USE_INTRINSIC_GUESS, crit);
  return d;
}

// Element-wise |a - b| <= tol * max(1, |b|).
void expect_mat_near(const cv::Mat& a, const cv::Mat& b, double tol, const std::string& what) {
  ASSERT_EQ(a.total(), b.total()) << what;
  cv::Mat x, y;
  a.reshape(1, 1).convertTo(x, CV_64F);
  b.reshape(1, 1).convertTo(y, CV_64F);
  for (int i = 0; i < x.cols; ++i)
    EXPECT_NEAR(x.at<double>(i), y.at<double>(i), tol * std::max(1.0, std::abs(y.at<double>(i))))
        << what << "[" << i << "]";
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(CalibrateStereo, OpenCvSamplesAllPairsFoundAndRmsBelowHalfPixel) {
  HF_REQUIRE_DATA(dir, "opencv-samples");
  const fs::path out = fresh_dir("stereo");
  Chain c("type: chessboard_source\nparams: { list: " + (dir / "stereo_calib.xml").string() + " }",
          out);
  // Every pair the list names (13: no pair 10), not a fixed list.
  cv::FileStorage list((dir / "stereo_calib.xml").string(), cv::FileStorage::READ);
  const int listed = static_cast<int>(list["imagelist"].size()) / 2;
  EXPECT_EQ(listed, 13);
  EXPECT_EQ(c.run(), listed);
  const auto& r = c.node().result();
  EXPECT_TRUE(r.stereo);
  EXPECT_EQ(r.used, listed);
  EXPECT_TRUE(r.rejected.empty());
  EXPECT_EQ(static_cast<int>(r.per_view.size()), listed);
  EXPECT_LE(r.rms, 0.5);
  EXPECT_GT(r.rms, 0.05);  // a real calibration has residuals; 0 would mean nothing was fitted
  // The same corners through OpenCV directly: the same intrinsics, rig and errors.
  ASSERT_EQ(static_cast<int>(c.seen.size()), listed);
  const Direct d = direct_opencv(c.seen);
  EXPECT_NEAR(r.rms, d.rms, 1e-6);
  EXPECT_NEAR(r.rms_left, d.rms_left, 1e-6);
  EXPECT_NEAR(r.rms_right, d.rms_right, 1e-6);

  // The file is what the runtime reads: rig + rectification, image size, RMS, per-pair errors.
  const synth::StereoRig rig = synth::read_stereo_rig((out / "calib.yml").string());
  EXPECT_EQ(rig.size, cv::Size(640, 480));
  ASSERT_FALSE(rig.Q.empty());
  ASSERT_FALSE(rig.P2.empty());
  cv::FileStorage f((out / "calib.yml").string(), cv::FileStorage::READ);
  EXPECT_NEAR(static_cast<double>(f["rms"]), d.rms, 1e-6);
  EXPECT_EQ(static_cast<int>(f["per_pair"].size()), listed);
  {
    cv::Mat M1, D1, M2, D2, R, T;
    f["M1"] >> M1, f["D1"] >> D1, f["M2"] >> M2, f["D2"] >> D2, f["R"] >> R, f["T"] >> T;
    expect_mat_near(M1, d.M1, 1e-6, "M1");
    expect_mat_near(D1, d.D1, 1e-6, "D1");
    expect_mat_near(M2, d.M2, 1e-6, "M2");
    expect_mat_near(D2, d.D2, 1e-6, "D2");
    expect_mat_near(R, d.R, 1e-6, "R");
    expect_mat_near(T, d.T, 1e-6, "T");
  }
  EXPECT_FALSE(fs::exists(out / "calib.yml.tmp"));
  // What each camera's views leave uncertain: 1-sigma [fx, fy, cx, cy] and one sigma per
  // distortion coefficient, each pair's tilt in both cameras, the warnings (a list).
  for (const char* cam : {"1", "2"}) {
    std::vector<double> k_std, d_std;
    cv::Mat D;
    f[std::string("M") + cam + "_std"] >> k_std;
    f[std::string("D") + cam + "_std"] >> d_std;
    f[std::string("D") + cam] >> D;
    ASSERT_EQ(k_std.size(), 4u) << cam;
    EXPECT_EQ(d_std.size(), D.total()) << cam;
    for (double s : k_std) EXPECT_GT(s, 0) << cam;
  }
  EXPECT_EQ(r.left.camera_matrix_std.size(), 4u);
  EXPECT_EQ(r.right.camera_matrix_std.size(), 4u);
  for (const auto& e : f["per_pair"]) {
    const double t = e["tilt_deg"], tr = e["tilt_right_deg"];
    EXPECT_GE(t, 0);
    EXPECT_LT(t, 90);
    EXPECT_NEAR(t, tr, 15);  // the two cameras look the same way
  }
  EXPECT_TRUE(f["warnings"].isSeq());
  EXPECT_EQ(f["warnings"].size(), r.warnings.size());
  // OpenCV's sample board: the baseline is a few squares; rectified rows agree (P2 is a shift).
  const double tx = rig.P2.at<double>(0, 3) / rig.P2.at<double>(0, 0);
  EXPECT_LT(tx, 0);
  EXPECT_NEAR(rig.P1.at<double>(1, 2), rig.P2.at<double>(1, 2), 1e-9);
}

TEST(CalibrateStereo, MonoVariantCalibratesTheLeftCamera) {
  HF_REQUIRE_DATA(dir, "opencv-samples");
  const fs::path out = fresh_dir("mono");
  Chain c("type: chessboard_source\nparams: { left_glob: \"" + (dir / "left*.jpg").string() +
              "\", mono: true }",
          out);
  EXPECT_EQ(c.run(), 13);
  const auto& r = c.node().result();
  EXPECT_FALSE(r.stereo);
  EXPECT_EQ(r.used, 13);
  ASSERT_EQ(c.seen.size(), 13u);
  const Direct d = direct_opencv(c.seen);
  EXPECT_NEAR(r.rms, d.rms, 1e-6);
  cv::FileStorage f((out / "calib.yml").string(), cv::FileStorage::READ);
  cv::Mat M, D;
  f["camera_matrix"] >> M;
  f["distortion_coefficients"] >> D;
  ASSERT_EQ(M.size(), cv::Size(3, 3));
  expect_mat_near(M, d.M1, 1e-6, "camera_matrix");
  expect_mat_near(D, d.D1, 1e-6, "distortion_coefficients");
  // OpenCV's published calibration of this camera (left_intrinsics.yml, made by its calibration
  // sample with a fixed aspect ratio, RMS 0.39 px): the same focal length and centre within 1 %.
  cv::FileStorage ref((dir / "left_intrinsics.yml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(ref.isOpened()) << dir / "left_intrinsics.yml";
  cv::Mat K;
  ref["camera_matrix"] >> K;
  ASSERT_EQ(K.size(), cv::Size(3, 3));
  EXPECT_NEAR(static_cast<double>(ref["avg_reprojection_error"]), r.rms, 0.05);
  for (auto [i, j] : {std::pair{0, 0}, {1, 1}, {0, 2}, {1, 2}})
    EXPECT_NEAR(M.at<double>(i, j), K.at<double>(i, j), 0.01 * K.at<double>(i, j))
        << "K(" << i << "," << j << ")";
}

TEST(ChessboardCorners, MatchesDirectOpenCvAndRejectsBlankViews) {
  HF_REQUIRE_DATA(dir, "opencv-samples");
  const cv::Mat img = cv::imread((dir / "left01.jpg").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  NodeRunner r("type: chessboard_corners\nparams: { cols: 9, rows: 6 }");
  r.set("left", img);
  r.set("right", cv::Mat(img.size(), CV_8UC3, cv::Scalar::all(128)));
  r.step();
  const auto* c = r.get<ChessboardCorners>("corners");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->found_left);
  EXPECT_FALSE(c->found_right);
  EXPECT_EQ(c->reason, "no chessboard in the right view");

  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> ref;
  ASSERT_TRUE(cv::findChessboardCorners(
      gray, {9, 6}, ref, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE));
  cv::cornerSubPix(gray, ref, {11, 11}, {-1, -1},
                   {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01});
  ASSERT_EQ(c->left.size(), ref.size());
  for (size_t i = 0; i < ref.size(); ++i) EXPECT_LT(cv::norm(c->left[i] - ref[i]), 1e-4);
}

TEST(ChessboardCorners, WrongImageTypeAndEmptyInput) {
  NodeRunner r("type: chessboard_corners");
  r.step();
  EXPECT_TRUE(r.output("corners").empty());
  r.set("left", cv::Mat(48, 64, CV_16UC1, cv::Scalar(0)));
  EXPECT_NE(what_of([&] { r.step(); }).find("input 'left': expected an 8UC3 or 8UC1 image"),
            std::string::npos);
}

TEST(CalibrateCamera, TooFewUsableViewsIsAnError) {
  const fs::path out = fresh_dir("few");
  NodeRunner calib("type: calibrate_camera\nparams: { path: c.yml, min_views: 3 }");
  calib.set_out_dir(out);
  ChessboardCorners blank;
  blank.name = "blank";
  blank.reason = "no chessboard";
  calib.set("corners", blank);
  calib.step();
  EXPECT_EQ(what_of([&] { calib.close(); }), "calibrate_camera: 0 usable views, need at least 3");
  EXPECT_FALSE(fs::exists(out / "c.yml"));
}

TEST(ChessboardSource, GlobCountsMustAgree) {
  HF_REQUIRE_DATA(dir, "opencv-samples");
  NodeRunner r("type: chessboard_source\nparams: { left_glob: \"" + (dir / "left*.jpg").string() +
               "\", right_glob: \"" + (dir / "right0*.jpg").string() + "\" }");
  // 13 left views (left01..14 without 10), 9 right ones matching right0*.
  const std::string what = what_of([&] { r.step(); });
  EXPECT_NE(what.find("left_glob matches 13 files but right_glob 9"), std::string::npos) << what;
}

}  // namespace
}  // namespace hf
