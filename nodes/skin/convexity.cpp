#include "nodes/skin/convexity.hpp"

#include <algorithm>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace hf::nodes {

std::vector<int> contour_hull(const std::vector<cv::Point>& contour) {
  if (contour.empty()) return {};
  int y0 = contour[0].y, y1 = contour[0].y;
  for (const cv::Point& p : contour) y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  // Per row, the first index of its leftmost and of its rightmost point.
  std::vector<int> left(size_t(y1 - y0) + 1, -1), right(left.size(), -1);
  for (int i = 0; i < static_cast<int>(contour.size()); ++i) {
    const size_t r = size_t(contour[i].y - y0);
    if (left[r] < 0 || contour[i].x < contour[left[r]].x) left[r] = i;
    if (right[r] < 0 || contour[i].x > contour[right[r]].x) right[r] = i;
  }
  std::vector<int> cand;  // ordered by (y, x)
  cand.reserve(2 * left.size());
  for (size_t r = 0; r < left.size(); ++r) {
    if (left[r] < 0) continue;
    cand.push_back(left[r]);
    if (contour[right[r]].x != contour[left[r]].x) cand.push_back(right[r]);
  }
  const int m = static_cast<int>(cand.size());
  if (m < 3) {
    std::sort(cand.begin(), cand.end());
    return cand;
  }
  const auto cross = [&](int o, int a, int b) {
    const cv::Point &po = contour[o], &pa = contour[a], &pb = contour[b];
    return int64_t(pa.x - po.x) * (pb.y - po.y) - int64_t(pa.y - po.y) * (pb.x - po.x);
  };
  std::vector<int> h(size_t(2 * m));
  int k = 0;  // one chain, then the other; a non-left turn (collinear too) drops the middle point
  for (int i = 0; i < m; ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], cand[i]) <= 0) --k;
    h[k++] = cand[i];
  }
  for (int i = m - 2, t = k + 1; i >= 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], cand[i]) <= 0) --k;
    h[k++] = cand[i];
  }
  h.resize(size_t(k - 1));  // the last is the first again
  std::sort(h.begin(), h.end());
  return h;
}

Convexity convexity(const std::vector<cv::Point>& contour, double min_depth_px,
                    const std::vector<int>* hull) {
  Convexity c;
  if (contour.size() < 4) return c;
  if (hull && !hull->empty()) {
    c.hull = *hull;
  } else {
    c.hull = contour_hull(contour);
  }
  if (c.hull.size() < 3) return c;
  std::vector<cv::Vec4i> defects;
  try {
    cv::convexityDefects(contour, c.hull, defects);
  } catch (const cv::Exception&) {
    // Self-intersecting contours (rare, from 1-px bridges) have no usable defects.
    return c;
  }
  for (const auto& d : defects) {
    const double depth = d[3] / 256.0;
    (depth > min_depth_px ? c.deep : c.shallow).push_back({d[0], d[1], d[2], depth});
  }
  const auto by_start = [](const Defect& a, const Defect& b) { return a.start < b.start; };
  std::sort(c.deep.begin(), c.deep.end(), by_start);
  std::sort(c.shallow.begin(), c.shallow.end(), by_start);
  return c;
}

}  // namespace hf::nodes
