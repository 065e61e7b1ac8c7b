// Fuzzes calibration-file reading: any text is read as an OpenCV FileStorage calibration the way
// the stereo nodes (read_stereo_rig) and screen_pose (camera_matrix / distortion_coefficients)
// read it. A RuntimeError naming the file and matrix is the expected outcome; every matrix that
// comes back must have the size and finiteness its consumer relies on.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "nodes/calib/calibration_reader.hpp"
#include "nodes/synth/stereo_rig.hpp"

namespace {
void expect(bool ok) {
  if (!ok) std::abort();
}
void expect_finite(const cv::Mat& m) {
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) expect(std::isfinite(m.at<double>(r, c)));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto in = hf::calib::CalibrationReader::from_text(text, "fuzz.yml");
    try {
      const cv::Mat k = in.camera_matrix("camera_matrix", false);
      const cv::Mat d = in.distortion("distortion_coefficients", false);
      expect(k.empty() || (k.rows == 3 && k.cols == 3 && k.at<double>(0, 0) > 0));
      expect(d.empty() || d.rows == 1);
      expect_finite(k);
      expect_finite(d);
    } catch (const hf::RuntimeError&) {
    }
    const hf::synth::StereoRig rig = hf::synth::read_stereo_rig(in);
    expect(rig.M1.rows == 3 && rig.M1.cols == 3 && rig.M2.rows == 3 && rig.M2.cols == 3);
    expect(rig.R.rows == 3 && rig.R.cols == 3 && rig.T.rows == 3 && rig.T.cols == 1);
    expect(rig.Q.empty() || (rig.Q.rows == 4 && rig.Q.cols == 4));
    expect(rig.P1.empty() || (rig.P1.rows == 3 && rig.P1.cols == 4));
    expect(rig.P2.empty() || (rig.P2.rows == 3 && rig.P2.cols == 4));
    for (const cv::Mat* m : {&rig.M1, &rig.D1, &rig.M2, &rig.D2, &rig.R, &rig.T, &rig.E, &rig.F,
                             &rig.R1, &rig.R2, &rig.P1, &rig.P2, &rig.Q})
      expect_finite(*m);
    expect(rig.size.width > 0 && rig.size.height > 0);
  } catch (const hf::RuntimeError&) {
  }
  return 0;
}
