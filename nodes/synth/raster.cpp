#include "nodes/synth/raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hf::synth {

namespace {

constexpr double kNear = 1.0;  // mm: primitives reaching closer than this cover the whole image

bool hit_sphere(const cv::Vec3d& c, double r, const cv::Vec3d& o, const cv::Vec3d& d, double& s,
                cv::Vec3d& n) {
  const cv::Vec3d oc = o - c;
  const double a = d.dot(d), b = d.dot(oc), cc = oc.dot(oc) - r * r;
  const double h = b * b - a * cc;
  if (h < 0) return false;
  s = (-b - std::sqrt(h)) / a;
  if (s <= 0) return false;
  n = (o + s * d - c) * (1.0 / r);
  return true;
}

bool hit_capsule(const Primitive& p, const cv::Vec3d& o, const cv::Vec3d& d, double& s,
                 cv::Vec3d& n) {
  const cv::Vec3d ba = p.b - p.a;
  const double len = std::sqrt(ba.dot(ba));
  if (len < 1e-9) return hit_sphere(p.a, p.r, o, d, s, n);
  const cv::Vec3d u = ba * (1.0 / len);
  const cv::Vec3d oa = o - p.a;
  const double du = d.dot(u), oau = oa.dot(u);
  const double qa = d.dot(d) - du * du;
  const double qb = oa.dot(d) - oau * du;
  const double qc = oa.dot(oa) - oau * oau - p.r * p.r;
  if (qa > 1e-12) {
    const double h = qb * qb - qa * qc;
    if (h < 0) return false;  // misses the infinite cylinder, hence both caps too
    const double t = (-qb - std::sqrt(h)) / qa;
    const double axial = oau + t * du;
    if (axial >= 0 && axial <= len && t > 0) {
      s = t;
      n = (oa + t * d - axial * u) * (1.0 / p.r);
      return true;
    }
    return hit_sphere(axial < 0 ? p.a : p.b, p.r, o, d, s, n);
  }
  // Looking along the axis: the nearer cap.
  double s1, s2;
  cv::Vec3d n1, n2;
  const bool h1 = hit_sphere(p.a, p.r, o, d, s1, n1), h2 = hit_sphere(p.b, p.r, o, d, s2, n2);
  if (!h1 && !h2) return false;
  if (h1 && (!h2 || s1 < s2)) {
    s = s1;
    n = n1;
  } else {
    s = s2;
    n = n2;
  }
  return true;
}

bool hit_ellipsoid(const Primitive& p, const cv::Vec3d& o, const cv::Vec3d& d, double& s,
                   cv::Vec3d& n) {
  const cv::Matx33d At = p.axes.t();
  cv::Vec3d ol = At * (o - p.a), dl = At * d;
  for (int i = 0; i < 3; ++i) {
    ol[i] /= p.half[i];
    dl[i] /= p.half[i];
  }
  const double a = dl.dot(dl), b = ol.dot(dl), c = ol.dot(ol) - 1;
  const double h = b * b - a * c;
  if (h < 0) return false;
  s = (-b - std::sqrt(h)) / a;
  if (s <= 0) return false;
  cv::Vec3d q = ol + s * dl;
  for (int i = 0; i < 3; ++i) q[i] /= p.half[i];
  n = p.axes * q;
  n *= 1.0 / cv::norm(n);
  return true;
}

bool hit_box(const Primitive& p, const cv::Vec3d& o, const cv::Vec3d& d, double& s, cv::Vec3d& n) {
  const cv::Matx33d At = p.axes.t();
  const cv::Vec3d ol = At * (o - p.a), dl = At * d;
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis = 0;
  double sign = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dl[i]) < 1e-12) {
      if (std::abs(ol[i]) > p.half[i]) return false;
      continue;
    }
    double t1 = (-p.half[i] - ol[i]) / dl[i], t2 = (p.half[i] - ol[i]) / dl[i];
    double sg = -1;
    if (t1 > t2) {
      std::swap(t1, t2);
      sg = 1;
    }
    if (t1 > t_near) {
      t_near = t1;
      axis = i;
      sign = sg;
    }
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far || t_near <= 0) return false;
  s = t_near;
  cv::Vec3d nl(0, 0, 0);
  nl[axis] = sign;
  n = p.axes * nl;
  return true;
}

}  // namespace

Primitive Primitive::capsule(const cv::Vec3d& a, const cv::Vec3d& b, double r, uint8_t label,
                             uint8_t material) {
  Primitive p;
  p.kind = Kind::capsule;
  p.a = a;
  p.b = b;
  p.r = r;
  p.label = label;
  p.material = material;
  return p;
}

Primitive Primitive::ellipsoid(const cv::Vec3d& c, const cv::Matx33d& axes, const cv::Vec3d& radii,
                               uint8_t label, uint8_t material) {
  Primitive p;
  p.kind = Kind::ellipsoid;
  p.a = c;
  p.axes = axes;
  p.half = radii;
  p.label = label;
  p.material = material;
  return p;
}

Primitive Primitive::box(const cv::Vec3d& c, const cv::Matx33d& axes, const cv::Vec3d& half,
                         uint8_t label, uint8_t material) {
  Primitive p = ellipsoid(c, axes, half, label, material);
  p.kind = Kind::box;
  return p;
}

Primitive Primitive::transformed(const cv::Matx33d& R, const cv::Vec3d& t) const {
  Primitive p = *this;
  p.a = R * a + t;
  p.b = R * b + t;
  p.axes = R * axes;
  return p;
}

bool intersect(const Primitive& p, const cv::Vec3d& o, const cv::Vec3d& d, double& s,
               cv::Vec3d& normal) {
  switch (p.kind) {
    case Primitive::Kind::capsule:
      return hit_capsule(p, o, d, s, normal);
    case Primitive::Kind::ellipsoid:
      return hit_ellipsoid(p, o, d, s, normal);
    case Primitive::Kind::box:
      return hit_box(p, o, d, s, normal);
  }
  return false;
}

void Buffers::reset(const Camera& cam) {
  const cv::Size size(cam.width, cam.height);
  depth.create(size, CV_32F);
  depth.setTo(std::numeric_limits<float>::infinity());
  label.create(size, CV_8U);
  label.setTo(0);
  material.create(size, CV_8U);
  material.setTo(0);
  normal.create(size, CV_32FC3);
  normal.setTo(cv::Scalar::all(0));
}

void Buffers::copy_from(const Buffers& o) {
  o.depth.copyTo(depth);
  o.label.copyTo(label);
  o.material.copyTo(material);
  o.normal.copyTo(normal);
}

Rasterizer::Rasterizer(const Camera& cam) : cam_(cam), rx_(cam.width), ry_(cam.height) {
  for (int u = 0; u < cam.width; ++u) rx_[u] = (u - cam.cx) / cam.fx;
  for (int v = 0; v < cam.height; ++v) ry_[v] = (v - cam.cy) / cam.fy;
}

cv::Rect Rasterizer::bounds(const Primitive& p) const {
  cv::Vec3d lo, hi;
  if (p.kind == Primitive::Kind::capsule) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(p.a[i], p.b[i]) - p.r;
      hi[i] = std::max(p.a[i], p.b[i]) + p.r;
    }
  } else {
    // Extent of an oriented box (an ellipsoid lies inside its box) along each camera axis.
    for (int i = 0; i < 3; ++i) {
      double e = 0;
      for (int k = 0; k < 3; ++k) e += std::abs(p.axes(i, k)) * p.half[k];
      lo[i] = p.a[i] - e;
      hi[i] = p.a[i] + e;
    }
  }
  const cv::Rect image(0, 0, cam_.width, cam_.height);
  if (hi[2] <= kNear) return {};
  if (lo[2] <= kNear) return image;
  double u0 = 1e18, u1 = -1e18, v0 = 1e18, v1 = -1e18;
  for (int c = 0; c < 8; ++c) {
    const cv::Point3d q(c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]);
    const cv::Point2d uv = cam_.project(q);
    u0 = std::min(u0, uv.x);
    u1 = std::max(u1, uv.x);
    v0 = std::min(v0, uv.y);
    v1 = std::max(v1, uv.y);
  }
  const int x0 = static_cast<int>(std::floor(std::max(u0, -1.0)));
  const int y0 = static_cast<int>(std::floor(std::max(v0, -1.0)));
  const int x1 = static_cast<int>(std::ceil(std::min(u1, cam_.width + 1.0)));
  const int y1 = static_cast<int>(std::ceil(std::min(v1, cam_.height + 1.0)));
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) & image;
}

cv::Rect Rasterizer::draw(const Primitive& p, Buffers& buf, const cv::Rect& clip) const {
  cv::Rect r = bounds(p);
  if (!clip.empty()) r &= clip;
  if (r.empty()) return r;
  const cv::Vec3d origin(0, 0, 0);
  for (int v = r.y; v < r.y + r.height; ++v) {
    float* dz = buf.depth.ptr<float>(v);
    uint8_t* lab = buf.label.ptr<uint8_t>(v);
    uint8_t* mat = buf.material.ptr<uint8_t>(v);
    cv::Vec3f* nor = buf.normal.ptr<cv::Vec3f>(v);
    for (int u = r.x; u < r.x + r.width; ++u) {
      double s;
      cv::Vec3d n;
      if (!intersect(p, origin, {rx_[u], ry_[v], 1.0}, s, n)) continue;
      // The ray's z component is 1, so the ray parameter is the depth.
      if (s >= dz[u]) continue;
      dz[u] = static_cast<float>(s);
      lab[u] = p.label;
      mat[u] = p.material;
      nor[u] =
          cv::Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
    }
  }
  return r;
}

}  // namespace hf::synth
