#include <gtest/gtest.h>

#include <filesystem>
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
      ++n;
    }
    calib.close();
    return n;
  }
  const nodes::CalibrateCamera& node() {
    return dynamic_cast<const nodes::CalibrateCamera&>(calib.node());
  }
};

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

  // The file is what the runtime reads: rig + rectification, image size, RMS, per-pair errors.
  const synth::StereoRig rig = synth::read_stereo_rig((out / "calib.yml").string());
  EXPECT_EQ(rig.size, cv::Size(640, 480));
  ASSERT_FALSE(rig.Q.empty());
  ASSERT_FALSE(rig.P2.empty());
  cv::FileStorage f((out / "calib.yml").string(), cv::FileStorage::READ);
  EXPECT_NEAR(static_cast<double>(f["rms"]), r.rms, 1e-9);
  EXPECT_EQ(static_cast<int>(f["per_pair"].size()), listed);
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
  EXPECT_LE(r.rms, 0.5);  // OpenCV's own result for this camera: 0.39 px
  cv::FileStorage f((out / "calib.yml").string(), cv::FileStorage::READ);
  cv::Mat M;
  f["camera_matrix"] >> M;
  ASSERT_EQ(M.size(), cv::Size(3, 3));
  EXPECT_GT(M.at<double>(0, 0), 400);
  EXPECT_LT(M.at<double>(0, 0), 700);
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
  EXPECT_THROW(r.step(), RuntimeError);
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
  EXPECT_THROW(calib.close(), RuntimeError);
  EXPECT_FALSE(fs::exists(out / "c.yml"));
}

TEST(ChessboardSource, GlobCountsMustAgree) {
  HF_REQUIRE_DATA(dir, "opencv-samples");
  NodeRunner r("type: chessboard_source\nparams: { left_glob: \"" + (dir / "left*.jpg").string() +
               "\", right_glob: \"" + (dir / "right0*.jpg").string() + "\" }");
  EXPECT_THROW(r.step(), RuntimeError);
}

}  // namespace
}  // namespace hf
