#include "nodes/capture/image_file.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace hf::nodes {

std::string truncation_problem(std::span<const uint8_t> b) {
  const size_t n = b.size();
  if (n >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) {
    // Writers may pad after the marker (zeros, a newline); the marker itself must be there.
    size_t end = n;
    while (end > 2 && (b[end - 1] == 0x00 || b[end - 1] == '\n' || b[end - 1] == '\r')) --end;
    if (end < 4 || b[end - 2] != 0xFF || b[end - 1] != 0xD9)
      return "truncated JPEG (no end-of-image marker)";
    return "";
  }
  static constexpr uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  static constexpr uint8_t kIend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  if (n >= 8 && std::equal(kPng, kPng + 8, b.begin())) {
    if (n < 8 + 12 || !std::equal(kIend, kIend + 8, b.end() - 8))
      return "truncated PNG (no IEND chunk at the end)";
  }
  return "";
}

cv::Mat read_image_file(const std::string& path, int flags, std::string& problem) {
  problem.clear();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problem = "cannot be read (missing or no permission)";
    return {};
  }
  const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>()};
  if (bytes.empty()) {
    problem = "empty file";
    return {};
  }
  problem = truncation_problem(bytes);
  if (!problem.empty()) return {};
  cv::Mat img;
  try {
    img = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    problem = "cannot be decoded: " + e.err;
    return {};
  }
  if (img.empty()) problem = "cannot be decoded (corrupt, or not an image)";
  return img;
}

}  // namespace hf::nodes
