#include "nodes/calib/calibrate_camera.hpp"

#include <filesystem>
#include <opencv2/calib3d.hpp>

#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec CalibrateCamera::spec() {
  return SpecBuilder<CalibrateCamera>("calibrate_camera", "calib")
      .summary(
          "Mono or stereo calibration + rectification from chessboard corners at close(), "
          "written as one OpenCV YAML with RMS, per-view errors and rejected views.")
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

void CalibrateCamera::open(const NodeEnv& env) {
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
  std::vector<cv::Mat> rv, tv;
  const auto criteria =
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6);
  res.rms_left = cv::calibrateCamera(obj, pl, size, M1, D1, rv, tv, cv::noArray(), cv::noArray(),
                                     per_view, 0, criteria);
  if (res.stereo) {
    res.rms_right = cv::calibrateCamera(obj, pr, size, M2, D2, rv, tv, 0, criteria);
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
    fs << (res.stereo ? "per_pair" : "per_view") << "[";
    for (const auto& [n, e] : res.per_view)
      fs << "{"
         << "name" << n << "error_px" << e << "}";
    fs << "]"
       << "rejected"
       << "[";
    for (const auto& [n, why] : res.rejected)
      fs << "{"
         << "name" << n << "reason" << why << "}";
    fs << "]";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out_path_, ec);
  if (ec) throw RuntimeError("cannot move calibration to '" + out_path_ + "': " + ec.message());
  result_ = std::move(res);
}

HF_REGISTER_NODE(CalibrateCamera)

}  // namespace hf::nodes
