// calibrate_camera: the calibration sink (Ng, Tan, Wong, 000_..., Sec. III-A). Collects the
// chessboard corners of every view and, at close(), calibrates and writes one OpenCV FileStorage
// YAML (written to a temporary file and renamed, so a reader never sees half a file).
//
// Stereo (every view a pair): calibrateCamera per camera, then stereoCalibrate refining both
// (CALIB_USE_INTRINSIC_GUESS) and stereoRectify (alpha `alpha`). Keys: image_width image_height
// M1 D1 M2 D2 R T E F R1 R2 P1 P2 Q rms (stereo RMS, px) rms_left rms_right, per_pair (name,
// error_px), rejected (name, reason), square_mm, pattern — the layout synthetic_stereo's
// calibration_out writes and read_stereo_rig reads.
// Mono (no right views): calibrateCamera; keys image_width image_height M1 D1 camera_matrix
// distortion_coefficients rms per_view rejected.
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

// What a calibration produced; also what tests check.
struct CalibrationResult {
  bool stereo = false;
  double rms = 0, rms_left = 0, rms_right = 0;
  int used = 0;
  std::map<std::string, double> per_view;       // name -> error (px)
  std::map<std::string, std::string> rejected;  // name -> reason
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
  std::string out_path_;
  std::map<int64_t, ChessboardCorners> views_;  // by frame, so the order does not matter
  CalibrationResult result_;
  bool done_ = false;
};

}  // namespace hf::nodes
