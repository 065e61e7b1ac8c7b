#include "nodes/calib/calibrate_camera.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec CalibrateCamera::spec() {
  return SpecBuilder<CalibrateCamera>("calibrate_camera", "calib")
      .summary(
          "Mono or stereo calibration + rectification from chessboard corners at close(), "
          "written as one OpenCV YAML with RMS, per-view errors and rejected views, and what the "
          "views leave uncertain: 1-sigma intrinsics from the reprojection Jacobian "
          "(camera_matrix_std [fx, fy, cx, cy] and distortion_std; stereo M1_std D1_std M2_std "
          "D2_std; *_std_opencv: calibrateCameraExtended's own, which understates undetermined "
          "parameters), each view's board tilt (tilt_deg in per_view / per_pair) and warnings "
          "(focal length or principal point poorly constrained, every view nearly "
          "fronto-parallel; also printed on stderr).")
      .reference("Ng, Tan, Wong, Sec. III-A (stereo calibration and rectification)")
      .input<ChessboardCorners>("corners", "corners of one view or pair")
      .path(&Params::path, "path", "calibration YAML to write", PathRole::output)
      .param(&Params::cols, "cols", "inner corners per row", 2, 100)
      .param(&Params::rows, "rows", "inner corners per column", 2, 100)
      .param(&Params::square_mm, "square_mm", "chessboard square size (mm)", 0.001, 1e4)
      .param(&Params::alpha, "alpha", "stereoRectify alpha: 0 = only valid pixels, 1 = all", -1, 1)
      .param(&Params::min_views, "min_views", "fewest usable views to calibrate", 1, 1000)
      .example(
          "- id: calibrate\n  type: calibrate_camera\n  inputs: { corners: corners.corners }"
          "\n  params: { path: stereo_calib.yml, square_mm: 25 }")
      .build();
}

namespace {

std::vector<double> to_vector(const cv::Mat& m, int from, int count) {
  std::vector<double> v;
  for (int i = from; i < from + count; ++i) v.push_back(m.at<double>(i));
  return v;
}

// 1-sigma of fx fy cx cy and the distortion coefficients from the Jacobian of the reprojection
// at the solution: covariance = sigma^2 (J^T J)^-1, sigma^2 = SSE / (2 points - parameters)
// (Hartley & Zisserman, Sec. 5.1.3), over the parameters calibrateCamera fits with flags 0 (the
// intrinsics, then rvec, tvec per view). OpenCV 4.6 inverts J^T J unscaled with an SVD
// pseudo-inverse, which drops a near-null direction instead of reporting it: on views that leave
// the focal length free it returns sigmas of a tenth of a pixel. Here each parameter is scaled to
// a unit diagonal first, and a matrix that is not positive definite gives infinite sigmas.
std::vector<double> intrinsics_std(const std::vector<std::vector<cv::Point3f>>& obj,
                                   const std::vector<std::vector<cv::Point2f>>& pts,
                                   const cv::Mat& K, const cv::Mat& D,
                                   const std::vector<cv::Mat>& rvecs,
                                   const std::vector<cv::Mat>& tvecs) {
  const int n_dist = static_cast<int>(D.total()), n_in = 4 + n_dist;
  const int n_views = static_cast<int>(obj.size()), n = n_in + 6 * n_views;
  cv::Mat jtj = cv::Mat::zeros(n, n, CV_64F);
  double sse = 0;
  int coords = 0;
  for (int v = 0; v < n_views; ++v) {
    std::vector<cv::Point2f> proj;
    cv::Mat jac;  // per point row: d/d(rvec 3, tvec 3, fx fy, cx cy, distortion)
    cv::projectPoints(obj[v], rvecs[v], tvecs[v], K, D, proj, jac);
    for (size_t i = 0; i < proj.size(); ++i) {
      const cv::Point2f e = proj[i] - pts[v][i];
      sse += e.x * e.x + e.y * e.y;
    }
    coords += 2 * static_cast<int>(proj.size());
    // Columns in the order of the parameter vector: intrinsics, then this view's extrinsics.
    cv::Mat j(jac.rows, n_in + 6, CV_64F);
    jac.colRange(6, 10 + n_dist).copyTo(j.colRange(0, n_in));
    jac.colRange(0, 6).copyTo(j.colRange(n_in, n_in + 6));
    const cv::Mat jj = j.t() * j;
    const int e0 = n_in + 6 * v;
    jtj(cv::Rect(0, 0, n_in, n_in)) += jj(cv::Rect(0, 0, n_in, n_in));
    jj(cv::Rect(n_in, 0, 6, n_in)).copyTo(jtj(cv::Rect(e0, 0, 6, n_in)));
    jj(cv::Rect(0, n_in, n_in, 6)).copyTo(jtj(cv::Rect(0, e0, n_in, 6)));
    jj(cv::Rect(n_in, n_in, 6, 6)).copyTo(jtj(cv::Rect(e0, e0, 6, 6)));
  }
  std::vector<double> out(n_in, std::numeric_limits<double>::infinity());
  cv::Mat scale(n, 1, CV_64F);
  for (int i = 0; i < n; ++i) {
    const double d = jtj.at<double>(i, i);
    if (!(d > 0)) return out;  // a parameter the reprojection does not depend on at all
    scale.at<double>(i) = 1 / std::sqrt(d);
  }
  const cv::Mat scaled = jtj.mul(scale * scale.t());
  cv::Mat inv;
  if (coords <= n || cv::invert(scaled, inv, cv::DECOMP_CHOLESKY) == 0) return out;
  const double sigma2 = sse / (coords - n);
  for (int i = 0; i < n_in; ++i)
    out[i] = std::sqrt(sigma2 * inv.at<double>(i, i)) * scale.at<double>(i);
  return out;
}

// One camera's calibration: intrinsics, their sigmas, per-view errors and tilts.
struct MonoFit {
  double rms = 0;
  cv::Mat camera_matrix, distortion, per_view_error;
  std::vector<cv::Mat> rvecs;
  CameraFit fit;
};

MonoFit calibrate_one(const std::vector<std::vector<cv::Point3f>>& obj,
                      const std::vector<std::vector<cv::Point2f>>& pts, cv::Size size,
                      const std::vector<std::string>& names, const cv::TermCriteria& criteria) {
  MonoFit m;
  std::vector<cv::Mat> tvecs;
  cv::Mat std_intrinsics;
  m.rms = cv::calibrateCamera(obj, pts, size, m.camera_matrix, m.distortion, m.rvecs, tvecs,
                              std_intrinsics, cv::noArray(), m.per_view_error, 0, criteria);
  const int n_dist = static_cast<int>(m.distortion.total());
  // Order of std_intrinsics: fx fy cx cy, then the distortion coefficients in D's order.
  m.fit.opencv_camera_matrix_std = to_vector(std_intrinsics, 0, 4);
  m.fit.opencv_distortion_std = to_vector(std_intrinsics, 4, n_dist);
  const auto s = intrinsics_std(obj, pts, m.camera_matrix, m.distortion, m.rvecs, tvecs);
  m.fit.camera_matrix_std.assign(s.begin(), s.begin() + 4);
  m.fit.distortion_std.assign(s.begin() + 4, s.end());
  for (size_t i = 0; i < names.size(); ++i) m.fit.tilt_deg[names[i]] = board_tilt_deg(m.rvecs[i]);
  return m;
}

void set_intrinsics(CameraFit& fit, const cv::Mat& M, const cv::Mat& D) {
  fit.camera_matrix = cv::Matx33d(M);
  fit.distortion.assign(D.begin<double>(), D.end<double>());
}

}  // namespace

double board_tilt_deg(const cv::Mat& rvec) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  // The board's z axis may point towards or away from the camera: the angle to the axis line.
  return std::acos(std::min(1.0, std::abs(R(2, 2)))) * 180 / CV_PI;
}

std::vector<std::string> calibration_warnings(const CameraFit& fit, cv::Size image_size,
                                              const std::string& camera) {
  std::vector<std::string> out;
  const std::string prefix = camera.empty() ? "" : camera + ": ";
  const auto& s = fit.camera_matrix_std;
  if (s.size() < 4) return out;
  const double fx = fit.camera_matrix(0, 0), fy = fit.camera_matrix(1, 1);
  const double cx = fit.camera_matrix(0, 2), cy = fit.camera_matrix(1, 2);

  std::string focal;
  if (s[0] > kMaxFocalStdRatio * fx)
    focal += cv::format("fx = %.1f \u00b1 %.1f px (%.1f%%)", fx, s[0], 100 * s[0] / fx);
  if (s[1] > kMaxFocalStdRatio * fy)
    focal += (focal.empty() ? "" : ", ") +
             cv::format("fy = %.1f \u00b1 %.1f px (%.1f%%)", fy, s[1], 100 * s[1] / fy);
  if (!focal.empty())
    out.push_back(prefix + "focal length poorly constrained: " + focal +
                  "; tilt the board 20-40 degrees in several views, in different directions");

  if (!fit.tilt_deg.empty()) {
    double lo = 180, hi = 0;
    for (const auto& [name, t] : fit.tilt_deg) lo = std::min(lo, t), hi = std::max(hi, t);
    if (hi < kMinMaxTiltDeg)
      out.push_back(
          prefix +
          cv::format("all views nearly fronto-parallel: the boards tilt %.1f-%.1f degrees "
                     "from the image plane (none %.0f or more), too little to separate the "
                     "focal length from the distance to the board; tilt the board 20-40 degrees "
                     "in several views",
                     lo, hi, kMinMaxTiltDeg));
  }

  std::string principal;
  if (s[2] > kMaxPrincipalStdRatio * image_size.width)
    principal += cv::format("cx = %.1f \u00b1 %.1f px (%.1f%% of the image width)", cx, s[2],
                            100 * s[2] / image_size.width);
  if (s[3] > kMaxPrincipalStdRatio * image_size.height)
    principal += (principal.empty() ? "" : ", ") +
                 cv::format("cy = %.1f \u00b1 %.1f px (%.1f%% of the image height)", cy, s[3],
                            100 * s[3] / image_size.height);
  if (!principal.empty())
    out.push_back(prefix + "principal point poorly constrained: " + principal +
                  "; add views with the board tilted 20-40 degrees and near the image corners");
  return out;
}

void CalibrateCamera::open(const NodeEnv& env) {
  id_ = env.node_id;
  out_path_ = env.output_path(p_.path).string();
  done_ = false;
}

void CalibrateCamera::process(ProcessContext& ctx) {
  if (const auto* c = ctx.get<ChessboardCorners>("corners")) views_[ctx.frame()] = *c;
}

void CalibrateCamera::close() {
  if (done_ || views_.empty()) return;
  done_ = true;
  std::vector<cv::Point3f> board;
  for (int r = 0; r < p_.rows; ++r)
    for (int c = 0; c < p_.cols; ++c)
      board.emplace_back(static_cast<float>(c * p_.square_mm), static_cast<float>(r * p_.square_mm),
                         0.f);
  const size_t n_corners = board.size();

  CalibrationResult res;
  res.stereo = views_.begin()->second.stereo;
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> pl, pr;
  std::vector<std::string> names;
  cv::Size size;
  for (const auto& [f, v] : views_) {
    std::string reason = v.reason;
    if (reason.empty() && v.stereo != res.stereo) reason = "mixes mono and stereo views";
    if (reason.empty() && size.area() && v.image_size != size) reason = "image size differs";
    if (reason.empty() && (v.left.size() != n_corners || (v.stereo && v.right.size() != n_corners)))
      reason = "corner count does not match the pattern";
    if (!reason.empty()) {
      res.rejected[v.name] = reason;
      continue;
    }
    size = v.image_size;
    obj.push_back(board);
    pl.push_back(v.left);
    if (v.stereo) pr.push_back(v.right);
    names.push_back(v.name);
  }
  res.used = static_cast<int>(obj.size());
  if (res.used < p_.min_views)
    throw RuntimeError("calibrate_camera: " + std::to_string(res.used) +
                       " usable views, need at least " + std::to_string(p_.min_views));

  cv::Mat M1, D1, M2, D2, R, T, E, F, R1, R2, P1, P2, Q, per_view;
  const auto criteria =
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6);
  MonoFit left = calibrate_one(obj, pl, size, names, criteria), right;
  res.rms_left = left.rms;
  M1 = left.camera_matrix;
  D1 = left.distortion;
  per_view = left.per_view_error;
  if (res.stereo) {
    right = calibrate_one(obj, pr, size, names, criteria);
    res.rms_right = right.rms;
    M2 = right.camera_matrix;
    D2 = right.distortion;
    res.rms = cv::stereoCalibrate(obj, pl, pr, M1, D1, M2, D2, size, R, T, E, F, per_view,
                                  cv::CALIB_USE_INTRINSIC_GUESS, criteria);
    cv::stereoRectify(M1, D1, M2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                      p_.alpha, size);
  } else {
    res.rms = res.rms_left;
  }
  for (size_t i = 0; i < names.size(); ++i) {
    // stereoCalibrate reports one error per camera: a pair's error is their RMS.
    double e = per_view.at<double>(static_cast<int>(i), 0);
    if (res.stereo) {
      const double er = per_view.at<double>(static_cast<int>(i), 1);
      e = std::sqrt(0.5 * (e * e + er * er));
    }
    res.per_view[names[i]] = e;
  }
  res.left = std::move(left.fit);
  set_intrinsics(res.left, M1, D1);
  res.warnings = calibration_warnings(res.left, size, res.stereo ? "left camera" : "");
  if (res.stereo) {
    res.right = std::move(right.fit);
    set_intrinsics(res.right, M2, D2);
    for (auto& w : calibration_warnings(res.right, size, "right camera"))
      res.warnings.push_back(std::move(w));
  }

  const std::string tmp = out_path_ + ".tmp";
  {
    cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw RuntimeError("cannot write calibration '" + tmp + "'");
    fs << "image_width" << size.width << "image_height" << size.height;
    fs << "pattern" << cv::Size(p_.cols, p_.rows) << "square_mm" << p_.square_mm;
    fs << "M1" << M1 << "D1" << D1;
    if (res.stereo) {
      fs << "M2" << M2 << "D2" << D2 << "R" << R << "T" << T << "E" << E << "F" << F;
      fs << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
      fs << "rms_left" << res.rms_left << "rms_right" << res.rms_right;
    } else {
      fs << "camera_matrix" << M1 << "distortion_coefficients" << D1;
    }
    fs << "rms" << res.rms << "views_used" << res.used;
    fs << "M1_std" << res.left.camera_matrix_std << "D1_std" << res.left.distortion_std;
    fs << "M1_std_opencv" << res.left.opencv_camera_matrix_std << "D1_std_opencv"
       << res.left.opencv_distortion_std;
    if (res.stereo) {
      fs << "M2_std" << res.right.camera_matrix_std << "D2_std" << res.right.distortion_std;
      fs << "M2_std_opencv" << res.right.opencv_camera_matrix_std << "D2_std_opencv"
         << res.right.opencv_distortion_std;
    } else {
      fs << "camera_matrix_std" << res.left.camera_matrix_std << "distortion_std"
         << res.left.distortion_std;
    }
    fs << (res.stereo ? "per_pair" : "per_view") << "[";
    for (const auto& [n, e] : res.per_view) {
      fs << "{"
         << "name" << n << "error_px" << e << "tilt_deg" << res.left.tilt_deg.at(n);
      if (res.stereo) fs << "tilt_right_deg" << res.right.tilt_deg.at(n);
      fs << "}";
    }
    fs << "]"
       << "rejected"
       << "[";
    for (const auto& [n, why] : res.rejected)
      fs << "{"
         << "name" << n << "reason" << why << "}";
    fs << "]"
       << "warnings"
       << "[";
    for (const auto& w : res.warnings) fs << w;
    fs << "]";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out_path_, ec);
  if (ec) throw RuntimeError("cannot move calibration to '" + out_path_ + "': " + ec.message());
  for (const auto& w : res.warnings)
    std::fprintf(stderr, "calibrate_camera '%s': warning: %s\n", id_.c_str(), w.c_str());
  result_ = std::move(res);
}

HF_REGISTER_NODE(CalibrateCamera)

}  // namespace hf::nodes
