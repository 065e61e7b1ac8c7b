#include "nodes/skin/convexity.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace hf::nodes {

Convexity convexity(const std::vector<cv::Point>& contour, double min_depth_px,
                    const std::vector<int>* hull) {
  Convexity c;
  if (contour.size() < 4) return c;
  if (hull && !hull->empty()) {
    c.hull = *hull;
  } else {
    cv::convexHull(contour, c.hull, false, false);
    std::sort(c.hull.begin(), c.hull.end());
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
