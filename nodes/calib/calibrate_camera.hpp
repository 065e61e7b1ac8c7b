// calibrate_camera: the calibration sink (Ng, Tan, Wong, 000_..., Sec. III-A). Collects the
// chessboard corners of every view and, at close(), calibrates and writes one OpenCV FileStorage
// YAML (written to a temporary file and renamed, so a reader never sees half a file). It also says
// what the views do not determine: the 1-sigma uncertainty of every intrinsic, each view's board
// tilt, and warnings when the focal length or the principal point is poorly constrained or every
// view is nearly fronto-parallel (boards all parallel to one another leave the focal length
// undetermined, Zhang 2000, Sec. 3.3). The sigmas come from the reprojection Jacobian at
// calibrateCameraExtended's solution, each parameter scaled before the inversion; the
// *_std_opencv keys keep calibrateCameraExtended's own stdDeviationsIntrinsics, which on
// near-fronto-parallel views understate the focal length's sigma by orders of magnitude (ESP32
// views: 0.07 px against 93 px; see intrinsics_std in the .cpp).
//
// Stereo (every view a pair): calibrateCamera per camera, then stereoCalibrate refining both
// (CALIB_USE_INTRINSIC_GUESS) and stereoRectify (alpha `alpha`). Keys: image_width image_height
// M1 D1 M2 D2 R T E F R1 R2 P1 P2 Q rms (stereo RMS, px) rms_left rms_right, per_pair (name,
// error_px, tilt_deg of the left camera, tilt_right_deg), rejected (name, reason), square_mm,
// pattern — the layout synthetic_stereo's calibration_out writes and read_stereo_rig reads — and
// M1_std M2_std ([fx, fy, cx, cy], 1 sigma, px) D1_std D2_std (one per coefficient of D1/D2),
// M1_std_opencv D1_std_opencv M2_std_opencv D2_std_opencv, from each camera's own calibration
// (stereoCalibrate reports none), and warnings.
// Mono (no right views): calibrateCamera; keys image_width image_height M1 D1 camera_matrix
// distortion_coefficients rms per_view (name, error_px, tilt_deg) rejected, camera_matrix_std
// (= M1_std) distortion_std (= D1_std), M1_std_opencv D1_std_opencv and warnings (a list of
// sentences, [] when none; each is also printed on stderr at close).
//
// Inputs: corners (ChessboardCorners)   Outputs: none (a sink)
// Parameters: path, cols, rows, square_mm, alpha, min_views
//
//   - id: calibrate
//     type: calibrate_camera
//     inputs: { corners: corners.corners }
//     params: { path: stereo_calib.yml, square_mm: 25 }
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/node.hpp"
#include "nodes/calib/calib_types.hpp"

namespace hf::nodes {

struct CalibrateCameraParams {
  std::string path = "calibration.yml";
  int cols = 9, rows = 6;
  double square_mm = 25;
  double alpha = 0;
  int min_views = 3;
};

// Thresholds of the warnings. A warning means the views leave the value uncertain enough to
// matter downstream; each threshold says where that starts.
// fx or fy sigma above 2% of the focal length: every distance computed from the calibration
// (screen_pose's distance, stereo depth) scales with f, so 2% of f is 1 cm at 50 cm.
inline constexpr double kMaxFocalStdRatio = 0.02;
// Largest board tilt below 10 degrees: only a tilted board's foreshortening separates f from the
// board's distance (boards all parallel to one another leave f undetermined, Zhang 2000,
// Sec. 3.3), and it grows with sin(tilt): for a 200 mm board at 500 mm and f = 560 px the near
// edge is 2.3 px longer than the far one at 3 degrees, 7.8 px at 10, 22 px at 30, while the
// distortion coefficients can absorb a few pixels of such a change.
inline constexpr double kMinMaxTiltDeg = 10;
// cx (cy) sigma above 5% of the image width (height): the centre of the image is usually within a
// few percent of the true principal point, so the calibration then knows no more than that guess.
inline constexpr double kMaxPrincipalStdRatio = 0.05;

// One camera's intrinsics and how well the views determine them.
struct CameraFit {
  cv::Matx33d camera_matrix;              // as written (for stereo: after stereoCalibrate)
  std::vector<double> distortion;         // k1 k2 p1 p2 k3
  std::vector<double> camera_matrix_std;  // fx fy cx cy, 1 sigma (px); inf = undetermined
  std::vector<double> distortion_std;     // one per coefficient of `distortion`
  // calibrateCameraExtended's own sigmas (OpenCV 4.6), which understate undetermined parameters.
  std::vector<double> opencv_camera_matrix_std, opencv_distortion_std;
  std::map<std::string, double> tilt_deg;  // view name -> angle board normal / optical axis
};

// The warnings for one camera's fit (`camera`: "" for mono, "left camera" / "right camera").
std::vector<std::string> calibration_warnings(const CameraFit& fit, cv::Size image_size,
                                              const std::string& camera = "");

// Board tilt (degrees) of a view from its rvec: the angle between the board's normal (its z axis,
// column 2 of R) and the camera's optical axis; 0 = fronto-parallel.
double board_tilt_deg(const cv::Mat& rvec);

// What a calibration produced; also what tests check.
struct CalibrationResult {
  bool stereo = false;
  double rms = 0, rms_left = 0, rms_right = 0;
  int used = 0;
  std::map<std::string, double> per_view;       // name -> error (px)
  std::map<std::string, std::string> rejected;  // name -> reason
  CameraFit left, right;                        // mono: left only
  std::vector<std::string> warnings;            // empty when none
};

class CalibrateCamera final : public Node {
 public:
  using Params = CalibrateCameraParams;
  static NodeSpec spec();
  explicit CalibrateCamera(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  void reset() override { views_.clear(); }
  const CalibrationResult& result() const { return result_; }

 private:
  Params p_;
  std::string id_, out_path_;
  std::map<int64_t, ChessboardCorners> views_;  // by frame, so the order does not matter
  CalibrationResult result_;
  bool done_ = false;
};

}  // namespace hf::nodes
