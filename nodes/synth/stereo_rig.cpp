#include "nodes/synth/stereo_rig.hpp"

#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace hf::synth {

StereoRig make_stereo_rig(double baseline_mm, double distortion) {
  StereoRig r;
  r.M1 = (cv::Mat_<double>(3, 3) << 565.0, 0, 322.4, 0, 563.2, 236.8, 0, 0, 1);
  r.M2 = (cv::Mat_<double>(3, 3) << 559.6, 0, 317.1, 0, 558.9, 243.5, 0, 0, 1);
  r.D1 = (cv::Mat_<double>(1, 5) << -0.21, 0.09, 0.0008, -0.0006, -0.015) * distortion;
  r.D2 = (cv::Mat_<double>(1, 5) << -0.19, 0.07, -0.0005, 0.0009, -0.010) * distortion;
  cv::Rodrigues(cv::Vec3d(0.004, -0.011, 0.003), r.R);
  // The right camera sits `baseline_mm` to the right of the left one: C_right = (b, 0.4, -0.8).
  const cv::Mat C = (cv::Mat_<double>(3, 1) << baseline_mm, 0.4, -0.8);
  r.T = -r.R * C;
  const double tx = r.T.at<double>(0), ty = r.T.at<double>(1), tz = r.T.at<double>(2);
  const cv::Mat tx_m = (cv::Mat_<double>(3, 3) << 0, -tz, ty, tz, 0, -tx, -ty, tx, 0);
  r.E = tx_m * r.R;
  r.F = r.M2.inv().t() * r.E * r.M1.inv();
  r.F /= r.F.at<double>(2, 2);
  cv::stereoRectify(r.M1, r.D1, r.M2, r.D2, r.size, r.R, r.T, r.R1, r.R2, r.P1, r.P2, r.Q,
                    cv::CALIB_ZERO_DISPARITY, 0, r.size);
  return r;
}

void write_stereo_rig(const StereoRig& r, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!fs.isOpened()) throw std::runtime_error("cannot write stereo calibration '" + path + "'");
  fs << "image_width" << r.size.width << "image_height" << r.size.height;
  fs << "M1" << r.M1 << "D1" << r.D1 << "M2" << r.M2 << "D2" << r.D2;
  fs << "R" << r.R << "T" << r.T << "E" << r.E << "F" << r.F;
  fs << "R1" << r.R1 << "R2" << r.R2 << "P1" << r.P1 << "P2" << r.P2 << "Q" << r.Q;
}

StereoRig read_stereo_rig(const std::string& path) {
  return read_stereo_rig(calib::CalibrationReader::open(path));
}

StereoRig read_stereo_rig(const calib::CalibrationReader& in) {
  StereoRig r;
  r.size.width = in.dimension("image_width", r.size.width, 1 << 16);
  r.size.height = in.dimension("image_height", r.size.height, 1 << 16);
  r.M1 = in.camera_matrix("M1", true);
  r.D1 = in.distortion("D1", false);
  r.M2 = in.camera_matrix("M2", true);
  r.D2 = in.distortion("D2", false);
  r.R = in.rotation("R", true);
  r.T = in.translation("T", true);
  r.E = in.matrix("E", 3, 3, false);
  r.F = in.matrix("F", 3, 3, false);
  r.R1 = in.rotation("R1", false);
  r.R2 = in.rotation("R2", false);
  r.P1 = in.projection("P1", false);
  r.P2 = in.projection("P2", false);
  r.Q = in.disparity_to_depth("Q", false);
  return r;
}

}  // namespace hf::synth
