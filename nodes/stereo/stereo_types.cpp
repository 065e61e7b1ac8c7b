#include "nodes/stereo/stereo_types.hpp"

#include <algorithm>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"

namespace hf {

namespace {
nlohmann::json pt(const cv::Point2d& p) {
  return {p.x, p.y};
}
nlohmann::json pt(const cv::Point3d& p) {
  return {p.x, p.y, p.z};
}
}  // namespace

cv::Rect track_window(const HandContour* c, int margin_px, cv::Size image) {
  if (!c || c->points.empty() || c->image_size != image || margin_px < 0) return {};
  const cv::Rect box = cv::boundingRect(c->points);
  const cv::Rect grown(box.x - margin_px, box.y - margin_px, box.width + 2 * margin_px,
                       box.height + 2 * margin_px);
  return grown & cv::Rect({0, 0}, image);
}

void zero_outside(cv::Mat& m, const cv::Rect& r) {
  CV_Assert((r & cv::Rect({0, 0}, m.size())) == r);
  const size_t px = m.elemSize();
  for (int y = 0; y < m.rows; ++y) {
    uint8_t* row = m.ptr<uint8_t>(y);
    if (y < r.y || y >= r.y + r.height) {
      std::memset(row, 0, px * m.cols);
      continue;
    }
    std::memset(row, 0, px * r.x);
    std::memset(row + px * (r.x + r.width), 0, px * (m.cols - r.x - r.width));
  }
}

namespace {

// Sets the pixels of `old` outside `now` to 0.
void clear_left_behind(cv::Mat& m, const cv::Rect& old, const cv::Rect& now) {
  const size_t px = m.elemSize();
  for (int y = old.y; y < old.y + old.height; ++y) {
    uint8_t* row = m.ptr<uint8_t>(y);
    const int a = old.x, b = old.x + old.width;
    if (y < now.y || y >= now.y + now.height) {
      std::memset(row + px * a, 0, px * (b - a));
      continue;
    }
    const int l = std::min(b, now.x), r = std::max(a, now.x + now.width);
    if (l > a) std::memset(row + px * a, 0, px * (l - a));
    if (b > r) std::memset(row + px * r, 0, px * (b - r));
  }
}

}  // namespace

cv::Mat WindowBuffers::get(cv::Size size, int type, const cv::Rect& window) {
  CV_Assert((window & cv::Rect({0, 0}, size)) == window);
  cv::Mat out;
  cv::Rect old;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (Buffer& b : buffers_)
      if (b.mat.size() == size && b.mat.type() == type && only_header(b.mat)) {
        out = b.mat;  // now held twice: no other get() takes it
        old = b.window;
        b.window = window;
        break;
      }
  }
  if (!out.empty()) {
    clear_left_behind(out, old, window);
    return out;
  }
  out.create(size, type);
  zero_outside(out, window);
  std::lock_guard<std::mutex> lock(mu_);
  if (buffers_.size() < kBuffers) buffers_.push_back({out, window});
  return out;
}

void to_json(nlohmann::json& j, const HandContour& c) {
  j = {{"points", c.points.size()},
       {"perimeter", c.perimeter},
       {"area", c.area},
       {"finger_defects", c.finger_defects}};
}

void to_json(nlohmann::json& j, const HandFeatures2D& f) {
  nlohmann::json tips = nlohmann::json::array(), defects = nlohmann::json::array();
  for (const auto& t : f.tips) tips.push_back(pt(cv::Point2d(t)));
  for (const auto& d : f.defects) defects.push_back(pt(cv::Point2d(d)));
  j = {{"tips", tips},
       {"defects", defects},
       {"palm", pt(cv::Point2d(f.palm))},
       {"palm_radius", f.palm_radius},
       {"thumb", f.thumb},
       {"middle", f.middle}};
}

void to_json(nlohmann::json& j, const HandFeatures3D& f) {
  j = {{"palm", pt(f.palm)}, {"middle", pt(f.middle)}, {"thumb", pt(f.thumb)}};
}

void to_json(nlohmann::json& j, const HandFramePose& p) {
  nlohmann::json r = nlohmann::json::array(), cube = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) r.push_back({p.R(i, 0), p.R(i, 1), p.R(i, 2)});
  for (const auto& c : p.cube2d) cube.push_back(pt(c));
  j = {{"R", r},
       {"t", {p.t[0], p.t[1], p.t[2]}},
       {"angles_deg", {{"phi", p.phi}, {"theta", p.theta}, {"varphi", p.varphi}}},
       {"eq3_residual", p.eq3_residual},
       {"palm_middle_mm", p.palm_middle_mm},
       {"cube2d", cube}};
}

}  // namespace hf
