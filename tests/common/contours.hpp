// The hand of a binary mask for tests of the stereo AR nodes: its outer contour with the most
// points, as a HandContour of the mask's size (no hull; consumers compute it).
#pragma once

#include <opencv2/imgproc.hpp>
#include <vector>

#include "nodes/stereo/stereo_types.hpp"

namespace hf {

inline HandContour largest_contour(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> cs;
  cv::findContours(mask, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  HandContour c;
  for (auto& x : cs)
    if (x.size() > c.points.size()) c.points = x;
  c.image_size = mask.size();
  return c;
}

}  // namespace hf
