// Port types of the screen-region chain of the egocentric system (002_..., Sec. II-C..E): line
// segments from the Hough transform, lines split into horizontal and vertical, their
// intersection grid, the screen quadrilateral (corners TL, TR, BR, BL) and its pose.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "core/packet.hpp"

namespace hf {

// Segments (x1, y1, x2, y2) in pixels of an image of `image_size`.
struct LineSegments {
  std::vector<cv::Vec4f> lines;
  cv::Size image_size;
};

// Segments near 0 degrees (horizontal) and near 90 degrees (vertical). After line_extend every
// segment runs from image border to image border.
struct OrientedLines {
  std::vector<cv::Vec4f> horizontal, vertical;
  cv::Size image_size;
  bool extended = false;
};

// The intersection of every horizontal line h with every vertical line v, row-major
// (index h * vertical + v); `inside` marks those within the image.
struct LineIntersections {
  int horizontal = 0, vertical = 0;
  std::vector<cv::Point2f> points;
  std::vector<uint8_t> inside;
  cv::Size image_size;
  const cv::Point2f& at(int h, int v) const {
    return points[static_cast<size_t>(h * vertical + v)];
  }
  bool valid(int h, int v) const { return inside[static_cast<size_t>(h * vertical + v)] != 0; }
};

// The screen region: four corners in the order top-left, top-right, bottom-right, bottom-left.
// No plausible screen travels as an empty packet.
struct ScreenQuad {
  std::array<cv::Point2f, 4> corners{};
  cv::Size image_size;
  double score = 0;  // how the selection ranked it (contrast in grey levels, or 0)
  bool contains(cv::Point2f p) const;
  double width() const;   // mean of the top and bottom edge lengths
  double height() const;  // mean of the left and right edge lengths
  cv::Rect bounds() const;
  // bounds() grown by margin_frac of its width/height on each side, within an image of `size`:
  // where the screen-region chain searches the next frame (hough_lines, canny_edges).
  cv::Rect search_box(double margin_frac, cv::Size size) const;
};

// The screen plane's pose in the camera frame (mm), from solvePnP on the four corners.
struct ScreenPose {
  cv::Vec3d rvec, tvec;
  double distance_mm = 0;
  double reprojection_px = 0;
};

void to_json(nlohmann::json& j, const LineSegments& l);
void to_json(nlohmann::json& j, const OrientedLines& l);
void to_json(nlohmann::json& j, const LineIntersections& l);
void to_json(nlohmann::json& j, const ScreenQuad& q);
void to_json(nlohmann::json& j, const ScreenPose& p);

// The intersection of the infinite lines through segments a and b (Sec. II-C's 2x2 system);
// false when they are (nearly) parallel.
bool intersect_lines(const cv::Vec4f& a, const cv::Vec4f& b, cv::Point2f& out);

// Area of a quadrilateral (shoelace), px^2.
double quad_area(const std::array<cv::Point2f, 4>& q);

// True when q is a convex quadrilateral in TL, TR, BR, BL order (image y down) whose edges are
// at least min_side_px long.
bool plausible_quad(const std::array<cv::Point2f, 4>& q, double min_side_px);

}  // namespace hf

HF_DECLARE_TYPE(hf::LineSegments, "LineSegments")
HF_DECLARE_TYPE(hf::OrientedLines, "OrientedLines")
HF_DECLARE_TYPE(hf::LineIntersections, "LineIntersections")
HF_DECLARE_TYPE(hf::ScreenQuad, "ScreenQuad")
HF_DECLARE_TYPE(hf::ScreenPose, "ScreenPose")
