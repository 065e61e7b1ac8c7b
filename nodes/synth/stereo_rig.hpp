// The synthetic stereo rig's true calibration, in the OpenCV FileStorage YAML layout the
// calibration graphs write: M1 D1 M2 D2 R T E F R1 R2 P1 P2 Q image_width image_height.
// R, T map left-camera points into the right camera (X_right = R X_left + T, mm), as
// cv::stereoCalibrate returns them; R1..Q are cv::stereoRectify's output (alpha 0).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "nodes/calib/calibration_reader.hpp"

namespace hf::synth {

struct StereoRig {
  cv::Mat M1, D1, M2, D2, R, T, E, F, R1, R2, P1, P2, Q;
  cv::Size size{640, 480};
};

// A slightly imperfect webcam pair: different intrinsics, barrel distortion (scaled by
// `distortion`, 0 = none), a fraction of a degree of relative rotation, `baseline_mm` apart.
StereoRig make_stereo_rig(double baseline_mm, double distortion = 1.0);
void write_stereo_rig(const StereoRig& rig, const std::string& path);
// Reads and checks a rig (calib::CalibrationReader): M1, M2, R and T must be there; D1, D2, E, F,
// R1, R2, P1, P2 and Q are checked when present. Throws RuntimeError naming the file and matrix.
StereoRig read_stereo_rig(const std::string& path);
StereoRig read_stereo_rig(const calib::CalibrationReader& in);

}  // namespace hf::synth
