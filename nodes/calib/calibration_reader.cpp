#include "nodes/calib/calibration_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/error.hpp"

namespace hf::calib {
namespace {

constexpr int kMaxSide = 64;  // the largest calibration matrix is 4x4 (Q) or 1x14 (distortion)

std::string size_text(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

std::string file_text(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw RuntimeError("calibration '" + path + "': cannot read: " + std::strerror(errno));
  struct stat st {};
  std::string text;
  const bool regular = fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (regular && st.st_size <= kMaxCalibrationFileBytes) {
    text.resize(static_cast<size_t>(st.st_size));
    size_t got = 0;
    while (got < text.size()) {
      const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
      if (n <= 0) break;
      got += static_cast<size_t>(n);
    }
    text.resize(got);
  }
  ::close(fd);
  if (!regular) throw RuntimeError("calibration '" + path + "': not a regular file");
  if (st.st_size > kMaxCalibrationFileBytes)
    throw RuntimeError("calibration '" + path + "': " + std::to_string(st.st_size) +
                       " bytes, more than a calibration file has (limit " +
                       std::to_string(kMaxCalibrationFileBytes) + ")");
  if (text.empty()) throw RuntimeError("calibration '" + path + "': the file is empty");
  return text;
}

}  // namespace

CalibrationReader CalibrationReader::open(const std::string& path) {
  return from_text(file_text(path), path);
}

struct CalibrationReader::Doc {
  YAML::Node yaml;      // YAML or JSON: the top-level map
  cv::FileStorage xml;  // XML
  bool is_xml = false;
};

CalibrationReader CalibrationReader::from_text(const std::string& text, const std::string& name) {
  auto doc = std::make_shared<Doc>();
  const size_t start = text.find_first_not_of(" \t\r\n");
  doc->is_xml = start != std::string::npos && text[start] == '<';
  try {
    if (doc->is_xml) {
      // FileStorage reads a NUL-terminated string in memory; an embedded NUL would cut it short.
      if (text.find('\0') != std::string::npos)
        throw RuntimeError("calibration '" + name + "': not a text file (a NUL byte)");
      if (!doc->xml.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY))
        throw RuntimeError("calibration '" + name + "': not an OpenCV XML file");
      if (!doc->xml.root().isMap())
        throw RuntimeError("calibration '" + name + "': the top level is not a map of matrices");
    } else {
      // OpenCV writes "%YAML:1.0", which is no YAML directive: the line is dropped.
      std::string yaml = text;
      if (yaml.rfind("%YAML", 0) == 0) yaml.erase(0, std::min(yaml.find('\n'), yaml.size()));
      doc->yaml = YAML::Load(yaml);
      if (!doc->yaml.IsMap())
        throw RuntimeError("calibration '" + name + "': the top level is not a map of matrices");
    }
  } catch (const RuntimeError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw RuntimeError("calibration '" + name + "': cannot parse: line " +
                       std::to_string(e.mark.line + 1) + ", column " +
                       std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const cv::Exception& e) {
    throw RuntimeError("calibration '" + name + "': cannot parse: " + e.err);
  } catch (const std::exception& e) {
    throw RuntimeError("calibration '" + name + "': cannot parse: " + e.what());
  }
  return CalibrationReader(std::move(doc), name);
}

bool CalibrationReader::has(const std::string& key) const {
  if (doc_->is_xml) {
    const cv::FileNode n = doc_->xml[key];
    return !n.empty() && !n.isNone();
  }
  const YAML::Node n = doc_->yaml[key];
  return n.IsDefined() && !n.IsNull();
}

void CalibrationReader::fail(const std::string& key, const std::string& why,
                             const char* what) const {
  throw RuntimeError("calibration '" + name_ + "': " + what + " '" + key + "' " + why);
}

namespace {

// A YAML scalar as a number: decimal, or OpenCV's and YAML's spellings of NaN and infinity
// (.Nan, .nan, .Inf, -.Inf, ...). False when it is no number.
// Whether `n` exists and is of type `t` (a missing key of a const node is an invalid node, whose
// Type() throws).
bool yaml_is(const YAML::Node& n, YAML::NodeType::value t) {
  return n.IsDefined() && n.Type() == t;
}

bool yaml_number(const YAML::Node& n, double& out) {
  if (!yaml_is(n, YAML::NodeType::Scalar)) return false;
  std::string s = n.Scalar();
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (s == ".nan") return out = std::nan(""), true;
  if (s == ".inf" || s == "+.inf") return out = HUGE_VAL, true;
  if (s == "-.inf") return out = -HUGE_VAL, true;
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

bool yaml_int(const YAML::Node& n, int& out) {
  double v = 0;
  if (!yaml_number(n, v) || v != std::floor(v) || std::abs(v) > 1e9) return false;
  out = static_cast<int>(v);
  return true;
}

}  // namespace

// The matrix as written: rows x cols of dt d or f, checked for size and finiteness, as CV_64F.
cv::Mat CalibrationReader::read(const std::string& key, int rows, int cols, bool required) const {
  if (!has(key)) {
    if (required) fail(key, "is missing");
    return {};
  }
  int r = 0, c = 0;
  std::string dt;
  std::vector<double> values;
  if (doc_->is_xml) {
    const cv::FileNode node = doc_->xml[key];
    if (!node.isMap() || !node["rows"].isInt() || !node["cols"].isInt() || !node["dt"].isString() ||
        !node["data"].isSeq())
      fail(key, "is not a matrix (an opencv-matrix with rows, cols, dt and data)");
    r = static_cast<int>(node["rows"]);
    c = static_cast<int>(node["cols"]);
    dt = static_cast<std::string>(node["dt"]);
    for (const cv::FileNode& v : node["data"]) {
      if (!v.isReal() && !v.isInt()) fail(key, "has an element that is not a number");
      values.push_back(static_cast<double>(v));
    }
  } else {
    const YAML::Node node = doc_->yaml[key];
    if (!yaml_is(node, YAML::NodeType::Map) || !yaml_int(node["rows"], r) ||
        !yaml_int(node["cols"], c) || !yaml_is(node["dt"], YAML::NodeType::Scalar) ||
        !yaml_is(node["data"], YAML::NodeType::Sequence))
      fail(key, "is not a matrix (an opencv-matrix with rows, cols, dt and data)");
    dt = node["dt"].Scalar();
    for (const YAML::Node& v : node["data"]) {
      double x = 0;
      if (!yaml_number(v, x)) fail(key, "has an element that is not a number");
      values.push_back(x);
    }
  }
  if (r < 1 || c < 1 || r > kMaxSide || c > kMaxSide)
    fail(key, "has " + std::to_string(r) + "x" + std::to_string(c) +
                  " elements; a calibration matrix is at most " + std::to_string(kMaxSide) +
                  " on a side");
  if (dt != "d" && dt != "f") {
    if (dt.size() == 1 && std::string("ucswi").find(dt) != std::string::npos)
      fail(key, "holds integers (dt must be d or f, floating point)");
    fail(key, "has dt '" + dt + "'; a calibration matrix is one channel of d or f");
  }
  if (values.size() != static_cast<size_t>(r) * static_cast<size_t>(c))
    fail(key, "is " + std::to_string(r) + "x" + std::to_string(c) + " but holds " +
                  std::to_string(values.size()) + " values");
  if (rows > 0 && cols > 0 && (r != rows || c != cols))
    fail(key, "must be " + std::to_string(rows) + "x" + std::to_string(cols) + ", got " +
                  std::to_string(r) + "x" + std::to_string(c));
  cv::Mat d(r, c, CV_64F);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) {
      const double v = values[static_cast<size_t>(i * c + j)];
      if (!std::isfinite(v))
        fail(key, "has a non-finite element at (" + std::to_string(i) + ", " + std::to_string(j) +
                      "): " + std::to_string(v));
      d.at<double>(i, j) = v;
    }
  return d;
}

cv::Mat CalibrationReader::camera_matrix(const std::string& key, bool required) const {
  cv::Mat k = read(key, 3, 3, required);
  if (k.empty()) return k;
  if (!(k.at<double>(0, 0) > 0) || !(k.at<double>(1, 1) > 0))
    fail(key, "is no camera matrix: focal lengths fx = " + std::to_string(k.at<double>(0, 0)) +
                  ", fy = " + std::to_string(k.at<double>(1, 1)) + " must be > 0");
  if (k.at<double>(1, 0) != 0 || k.at<double>(2, 0) != 0 || k.at<double>(2, 1) != 0 ||
      std::abs(k.at<double>(2, 2) - 1) > 1e-9)
    fail(key, "is no camera matrix: its bottom rows must be [0 fy cy; 0 0 1]");
  return k;
}

cv::Mat CalibrationReader::distortion(const std::string& key, bool required) const {
  cv::Mat d = read(key, 0, 0, required);
  if (d.empty()) return d;
  const int n = d.rows * d.cols;
  if ((d.rows != 1 && d.cols != 1) || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14))
    fail(key, "must be 1xN or Nx1 distortion coefficients with N one of 4, 5, 8, 12, 14, got " +
                  size_text(d));
  return d.reshape(1, 1);
}

cv::Mat CalibrationReader::rotation(const std::string& key, bool required) const {
  cv::Mat r = read(key, 3, 3, required);
  if (r.empty()) return r;
  const double orth = cv::norm(r.t() * r - cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF);
  if (orth > 1e-3 || std::abs(cv::determinant(r) - 1) > 1e-3)
    fail(key, "is no rotation (R^T R differs from I by " + std::to_string(orth) +
                  ", det = " + std::to_string(cv::determinant(r)) + ")");
  return r;
}

cv::Mat CalibrationReader::translation(const std::string& key, bool required) const {
  cv::Mat t = read(key, 0, 0, required);
  if (t.empty()) return t;
  if (t.rows * t.cols != 3 || (t.rows != 1 && t.cols != 1))
    fail(key, "must be 3x1, got " + size_text(t));
  return t.reshape(1, 3);
}

cv::Mat CalibrationReader::projection(const std::string& key, bool required) const {
  cv::Mat p = read(key, 3, 4, required);
  if (p.empty()) return p;
  if (!(p.at<double>(0, 0) > 0) || !(p.at<double>(1, 1) > 0) || !(p.at<double>(2, 2) > 0))
    fail(key, "is no projection matrix: P(0,0), P(1,1) and P(2,2) must be > 0");
  return p;
}

cv::Mat CalibrationReader::disparity_to_depth(const std::string& key, bool required) const {
  cv::Mat q = read(key, 4, 4, required);
  if (q.empty()) return q;
  // Q(2,3) is the focal length, Q(3,2) -1 / baseline: either 0 makes every depth 0 or infinite.
  if (q.at<double>(2, 3) == 0 || q.at<double>(3, 2) == 0)
    fail(key,
         "is no disparity-to-depth matrix: Q(2,3) (focal length) and Q(3,2) (-1/baseline) "
         "must not be 0");
  return q;
}

cv::Mat CalibrationReader::matrix(const std::string& key, int rows, int cols, bool required) const {
  return read(key, rows, cols, required);
}

int CalibrationReader::dimension(const std::string& key, int fallback, int max) const {
  if (!has(key)) return fallback;
  int v = 0;
  const bool is_int = doc_->is_xml ? doc_->xml[key].isInt() : yaml_int(doc_->yaml[key], v);
  if (!is_int) fail(key, "must be an integer", "value");
  if (doc_->is_xml) v = static_cast<int>(doc_->xml[key]);
  if (v < 1 || v > max)
    fail(key, "must be within [1, " + std::to_string(max) + "], got " + std::to_string(v), "value");
  return v;
}

}  // namespace hf::calib
