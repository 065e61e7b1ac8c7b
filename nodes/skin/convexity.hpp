// Convex hull and convexity defects of a contour (Ng, Tan, Wong, 000_..., Sec. III-C): the defects
// whose farthest point lies more than `min_depth_px` from the hull, in contour order. Shared by
// hand_contour (choosing the hand among skin blobs) and hand_features (fingertips).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace hf::nodes {

struct Defect {
  int start = 0, end = 0, far = 0;  // contour indices
  double depth = 0;                 // px
};

struct Convexity {
  std::vector<int> hull;  // contour indices of the hull vertices, ascending
  std::vector<Defect> deep;
  std::vector<Defect> shallow;  // the others (depth > 0), in contour order
};

// The convex hull of a contour's points as contour indices, ascending, without collinear points:
// the point set of cv::convexHull (tested), in O(n + rows) instead of its sort. Only a row's
// leftmost and rightmost points can be vertices, so those, already ordered by row, go through
// Andrew's monotone chain. A point the contour passes twice (a 1-px spur traced out and back)
// gives its first index; cv::convexHull's choice there follows its unstable sort.
std::vector<int> contour_hull(const std::vector<cv::Point>& contour);

// `hull`: the contour's hull indices, ascending, as a previous call returned them
// (Convexity::hull), to skip recomputing them (the hull is the costly part); nullptr or empty =
// compute.
Convexity convexity(const std::vector<cv::Point>& contour, double min_depth_px,
                    const std::vector<int>* hull = nullptr);

}  // namespace hf::nodes
