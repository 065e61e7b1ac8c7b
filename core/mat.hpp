// cv::Mat as a port type ("Mat"), its JSON form (a summary, not the pixels), and the checks
// every image-consuming node makes at its boundary: an empty or wrongly typed image is an error
// that names the port and what was expected.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <string_view>

#include "core/node.hpp"

HF_DECLARE_TYPE(cv::Mat, "Mat")

namespace nlohmann {
template <>
struct adl_serializer<cv::Mat> {
  static void to_json(json& j, const cv::Mat& m);
};
}  // namespace nlohmann

namespace hf {

// "640x480 8UC3", or "empty".
std::string describe_mat(const cv::Mat& m);

// The Mat on `port`, checked: present, non-empty, and of `cv_type` (e.g. CV_8UC3; -1 = any
// type). Throws RuntimeError: "input 'depth': expected a 16UC1 image, got 640x480 8UC3".
const cv::Mat& require_mat(const ProcessContext& ctx, std::string_view port, int cv_type = -1);
// The same check for a Mat from elsewhere; `what` names it in the message.
void check_mat(const cv::Mat& m, int cv_type, std::string_view what);

}  // namespace hf
