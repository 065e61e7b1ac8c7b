#include "core/mat.hpp"

#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <opencv2/core/utility.hpp>
#include <optional>

void nlohmann::adl_serializer<cv::Mat>::to_json(json& j, const cv::Mat& m) {
  j = {{"rows", m.rows}, {"cols", m.cols}, {"type", cv::typeToString(m.type())}};
}

namespace hf {

void tune_allocator() {
  const char* env = std::getenv("HANDFLOW_MALLOC");
  if (env && std::strcmp(env, "default") == 0) return;
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 64 * 1024 * 1024);
}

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

bool only_header(const cv::Mat& m) {
  return m.u != nullptr && __atomic_load_n(&m.u->refcount, __ATOMIC_ACQUIRE) == 1;
}

void check_same_size(const cv::Mat& a, std::string_view a_what, const cv::Mat& b,
                     std::string_view b_what) {
  if (a.size() == b.size()) return;
  throw RuntimeError(std::string(a_what) + " is " + describe_mat(a) + " but " +
                     std::string(b_what) + " is " + describe_mat(b) +
                     ": they are read pixel for pixel together and must be the same size "
                     "(depth registered to the colour view)");
}

cv::Mat writable_mat(ProcessContext& ctx, std::string_view port, int cv_type) {
  const cv::Mat& m = require_mat(ctx, port, cv_type);
  // The pixels are this header's alone; the packet must be too, which take() checks.
  if (only_header(m))
    if (std::optional<cv::Mat> own = ctx.take<cv::Mat>(port)) return std::move(*own);
  return m.clone();
}

}  // namespace hf
