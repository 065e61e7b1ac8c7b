// Reading calibration files (OpenCV FileStorage YAML/XML, as calibrate_camera and
// synthetic_stereo write them), every matrix checked when it is read against what its consumers
// need: its size (3x3 K and R, 1xN or Nx1 distortion with N in {4, 5, 8, 12, 14}, 3x1 T, 3x4 P,
// 4x4 Q), floating-point elements (dt d or f), all finite, and plausible (K and P: fx, fy > 0
// and the bottom row of a camera; R: a rotation; Q: a finite depth for a finite disparity).
// A corrupt, truncated or implausible file is a RuntimeError naming the file and the matrix,
// never a matrix a consumer reads past the end of, or NaN poses.
//
// YAML and JSON files (OpenCV's "%YAML:1.0" dialect with !!opencv-matrix maps included) are
// parsed with yaml-cpp, not cv::FileStorage: OpenCV 4.6's YAML parser loops for ever on some
// malformed files and throws std::length_error on others (found by tests/fuzz/calibration_fuzz).
// XML files still go through cv::FileStorage.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace hf::calib {

// The largest calibration file read: a stereo calibration is a few KiB; the limit keeps a wrong
// path (a video, /dev/zero) from being parsed. FIFOs and devices are refused before opening.
inline constexpr long kMaxCalibrationFileBytes = 16L << 20;

class CalibrationReader {
 public:
  // Reads `path`: a regular file of at most kMaxCalibrationFileBytes that FileStorage can parse.
  static CalibrationReader open(const std::string& path);
  // Parses `text` as if it were the file `name` (tests, the fuzz harness).
  static CalibrationReader from_text(const std::string& text, const std::string& name);

  const std::string& name() const { return name_; }
  bool has(const std::string& key) const;

  // Each returns the matrix as CV_64F, or an empty Mat when `key` is absent and not `required`.
  cv::Mat camera_matrix(const std::string& key, bool required) const;  // 3x3
  cv::Mat distortion(const std::string& key, bool required) const;     // 1xN, N in {4,5,8,12,14}
  cv::Mat rotation(const std::string& key, bool required) const;       // 3x3, R^T R = I, det 1
  cv::Mat translation(const std::string& key, bool required) const;    // 3x1 (1x3 accepted)
  cv::Mat projection(const std::string& key, bool required) const;     // 3x4
  cv::Mat disparity_to_depth(const std::string& key, bool required) const;          // 4x4 Q
  cv::Mat matrix(const std::string& key, int rows, int cols, bool required) const;  // finite
  // An integer in [1, max]; `fallback` when absent.
  int dimension(const std::string& key, int fallback, int max) const;

 private:
  struct Doc;
  CalibrationReader(std::shared_ptr<const Doc> doc, std::string name)
      : doc_(std::move(doc)), name_(std::move(name)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& why,
                         const char* what = "matrix") const;
  cv::Mat read(const std::string& key, int rows, int cols, bool required) const;

  std::shared_ptr<const Doc> doc_;
  std::string name_;
};

}  // namespace hf::calib
