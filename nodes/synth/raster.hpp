// A small ray-casting rasteriser for quadric primitives (capsules, ellipsoids, oriented boxes):
// for every pixel in a primitive's projected bounding rectangle it intersects the pixel's ray with
// the primitive and keeps the nearest hit in a z-buffer. Colour, depth, silhouette and visibility
// therefore all come from the same buffer, and are consistent to the pixel.
//
// Pinhole camera, OpenCV conventions: pixel centres at integer coordinates, x right, y down,
// z forward, millimetres.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "nodes/synth/hand_model.hpp"

namespace hf::synth {

struct Camera {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;

  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  cv::Point2d project(const cv::Point3d& p) const {
    return {fx * p.x / p.z + cx, fy * p.y / p.z + cy};
  }
  // The same camera on a canvas enlarged by `margin` pixels on every side.
  Camera with_margin(int margin) const {
    return {fx, fy, cx + margin, cy + margin, width + 2 * margin, height + 2 * margin};
  }
};

struct Primitive {
  enum class Kind : uint8_t { capsule, ellipsoid, box };
  Kind kind = Kind::capsule;
  cv::Vec3d a, b;                         // capsule: segment end points; ellipsoid/box: a = centre
  double r = 0;                           // capsule radius
  cv::Matx33d axes = cv::Matx33d::eye();  // ellipsoid/box: columns are the local axes
  cv::Vec3d half{1, 1, 1};                // ellipsoid radii / box half sizes
  uint8_t label = 0;
  uint8_t material = 0;

  static Primitive capsule(const cv::Vec3d& a, const cv::Vec3d& b, double r, uint8_t label,
                           uint8_t material);
  static Primitive ellipsoid(const cv::Vec3d& c, const cv::Matx33d& axes, const cv::Vec3d& radii,
                             uint8_t label, uint8_t material);
  static Primitive box(const cv::Vec3d& c, const cv::Matx33d& axes, const cv::Vec3d& half,
                       uint8_t label, uint8_t material);
  // The same primitive after X -> R X + t.
  Primitive transformed(const cv::Matx33d& R, const cv::Vec3d& t) const;
};

// Nearest intersection of the ray o + s d (s > 0) with `p`: the ray parameter and the unit outward
// normal at the hit.
bool intersect(const Primitive& p, const cv::Vec3d& o, const cv::Vec3d& d, double& s,
               cv::Vec3d& normal);

// The z-buffer of one view. depth: CV_32F, z in mm, +inf = nothing; label, material: CV_8U;
// normal: CV_32FC3 (camera frame), valid where label != 0.
struct Buffers {
  cv::Mat depth, label, material, normal;
  void reset(const Camera& cam);
  void copy_from(const Buffers& other);
};

class Rasterizer {
 public:
  explicit Rasterizer(const Camera& cam);
  const Camera& camera() const { return cam_; }
  // Draws `p` into `buf` with a per-pixel depth test; returns the rectangle it covered (may be
  // empty). Only pixels inside `clip` are touched when it is non-empty.
  cv::Rect draw(const Primitive& p, Buffers& buf, const cv::Rect& clip = cv::Rect()) const;
  // The image rectangle that can contain `p`.
  cv::Rect bounds(const Primitive& p) const;

 private:
  Camera cam_;
  std::vector<double> rx_, ry_;  // ray direction (rx[u], ry[v], 1) of each pixel
};

}  // namespace hf::synth
