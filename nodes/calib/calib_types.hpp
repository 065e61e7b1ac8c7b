// Port types of the calibration graphs (Ng, Tan, Wong, 000_..., Sec. III-A): one chessboard view
// or stereo pair, and the corners found in it. A mono view has no right image.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/packet.hpp"

namespace hf {

struct ChessboardCorners {
  std::string name;  // e.g. "left01.jpg|right01.jpg"
  cv::Size image_size;
  bool stereo = false;
  bool found_left = false, found_right = false;
  std::vector<cv::Point2f> left, right;
  std::string reason;  // why the view cannot be used ("" when it can)
  bool usable() const { return reason.empty(); }
};

void to_json(nlohmann::json& j, const ChessboardCorners& c);

}  // namespace hf

HF_DECLARE_TYPE(hf::ChessboardCorners, "ChessboardCorners")
