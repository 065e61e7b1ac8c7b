#include "core/mat.hpp"

#include <opencv2/core/utility.hpp>

void nlohmann::adl_serializer<cv::Mat>::to_json(json& j, const cv::Mat& m) {
  j = {{"rows", m.rows}, {"cols", m.cols}, {"type", cv::typeToString(m.type())}};
}

namespace hf {

std::string describe_mat(const cv::Mat& m) {
  if (m.empty()) return "empty";
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " " + cv::typeToString(m.type());
}

void check_mat(const cv::Mat& m, int cv_type, std::string_view what) {
  if (m.empty() || (cv_type >= 0 && m.type() != cv_type)) {
    const std::string want =
        cv_type >= 0 ? "a " + cv::typeToString(cv_type) + " image" : "an image";
    throw RuntimeError(std::string(what) + ": expected " + want + ", got " + describe_mat(m));
  }
}

const cv::Mat& require_mat(const ProcessContext& ctx, std::string_view port, int cv_type) {
  const std::string what = "input '" + std::string(port) + "'";
  const cv::Mat* m = ctx.get<cv::Mat>(port);
  if (!m) throw RuntimeError(what + " is empty");
  check_mat(*m, cv_type, what);
  return *m;
}

}  // namespace hf
