// Pinhole geometry shared by lack_depth_angles' parts (the finger fit, the hidden-finger
// corridor, the node): pixels and depth to camera millimetres, rays onto the palm plane.
#pragma once

#include <cmath>

#include "nodes/joints/lack_depth_angles.hpp"

namespace hf::lack {

// The camera point of pixel (x, y) at depth z (mm), with the node's intrinsics.
inline cv::Vec3d back_project(double x, double y, double z, const DepthAnglesParams& k) {
  return {(x - k.cx) * z / k.focal_px, (y - k.cy) * z / k.focal_px, z};
}

// Where the camera ray through pixel (x, y) meets the plane.
inline cv::Vec3d ray_on_plane(cv::Point2f px, const Plane3& pl, const DepthAnglesParams& k) {
  const cv::Vec3d ray((px.x - k.cx) / k.focal_px, (px.y - k.cy) / k.focal_px, 1);
  const double den = ray.dot(pl.normal);
  const double t = std::abs(den) > 1e-9 ? pl.point.dot(pl.normal) / den : pl.point[2];
  return ray * t;
}

// The in-plane unit direction of the image direction `dir` at pixel `px`.
inline cv::Vec3d plane_direction(cv::Point2f px, cv::Point2f dir, const Plane3& pl,
                                 const DepthAnglesParams& k) {
  const cv::Vec3d a = ray_on_plane(px, pl, k), b = ray_on_plane(px + dir * 10.f, pl, k);
  cv::Vec3d d = b - a;
  d -= pl.normal * d.dot(pl.normal);
  const double n = cv::norm(d);
  return n > 1e-9 ? d / n : cv::Vec3d(0, 0, 0);
}

}  // namespace hf::lack
