#include "nodes/joints/lack_depth_angles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>

#include <opencv2/core/hal/intrin.hpp>

#include "core/registry.hpp"

namespace hf::lack {
namespace {

constexpr double kDeg = CV_PI / 180;
constexpr float kTruncMm = 8;       // residuals beyond this count as this (outliers, holes)
constexpr double kMaxMiddle = 100;  // the middle (PIP) joint's search limit, degrees
constexpr double kMinBase = -38, kMaxBase = 128;  // the base joint's search range, degrees
constexpr size_t kCoarsePoints = 80;      // points per finger in the dense coarse grid searches
constexpr size_t kFastCoarsePoints = 32;  // points per finger in the fast search's coarse stages

// The points of a finger in its flexion plane, as structure of arrays (SIMD): distance along the
// finger from the model's base joint, height above the mid-plane, squared distance across.
struct Cloud {
  std::vector<float> s, h, w2;
  size_t size() const { return s.size(); }
  void push(double s_, double h_, double w2_) {
    s.push_back(static_cast<float>(s_));
    h.push_back(static_cast<float>(h_));
    w2.push_back(static_cast<float>(w2_));
  }
};

// The model finger's three capsules in its flexion plane: (along, height) from the base joint.
struct Chain2 {
  std::array<cv::Vec2d, 3> a, d;
  std::array<double, 3> len, rad;
  std::array<double, 3> bend;  // base, middle, top flexion (degrees)
};

Chain2 chain2(int f, double b, double m, double t) {
  const auto& dims = hf::synth::default_dimensions();
  Chain2 c;
  cv::Vec2d p(0, 0);
  double cum = 0;
  const double ang[3] = {b, m, t};
  c.bend = {b, m, t};
  for (int k = 0; k < 3; ++k) {
    cum += ang[k];
    c.a[k] = p;
    c.d[k] = {std::cos(cum * kDeg), std::sin(cum * kDeg)};
    c.len[k] = k == 2 ? dims.length[f][k] - dims.radius[f][k] : dims.length[f][k];
    c.rad[k] = dims.radius[f][k];
    p += c.d[k] * c.len[k];
  }
  return c;
}

// Sum over the points of the truncated squared distance to the surface of the nearest capsule,
// the chain shifted by `offset` along the finger.
double cost(const Cloud& pts, const Chain2& c, double offset) {
  float ax[3], ay[3], dx[3], dy[3], len[3], rad[3];
  for (int k = 0; k < 3; ++k) {
    ax[k] = static_cast<float>(c.a[k][0] + offset);
    ay[k] = static_cast<float>(c.a[k][1]);
    dx[k] = static_cast<float>(c.d[k][0]);
    dy[k] = static_cast<float>(c.d[k][1]);
    len[k] = static_cast<float>(c.len[k]);
    rad[k] = static_cast<float>(c.rad[k]);
  }
  const size_t n = pts.size();
  const float *S = pts.s.data(), *H = pts.h.data(), *W = pts.w2.data();
  size_t i = 0;
  float sum = 0;
#if CV_SIMD128
  {
    cv::v_float32x4 acc = cv::v_setzero_f32();
    const cv::v_float32x4 zero = cv::v_setzero_f32(), trunc = cv::v_setall_f32(kTruncMm);
    cv::v_float32x4 vax[3], vay[3], vdx[3], vdy[3], vlen[3], vrad[3];
    for (int k = 0; k < 3; ++k) {
      vax[k] = cv::v_setall_f32(ax[k]);
      vay[k] = cv::v_setall_f32(ay[k]);
      vdx[k] = cv::v_setall_f32(dx[k]);
      vdy[k] = cv::v_setall_f32(dy[k]);
      vlen[k] = cv::v_setall_f32(len[k]);
      vrad[k] = cv::v_setall_f32(rad[k]);
    }
    for (; i + 4 <= n; i += 4) {
      const cv::v_float32x4 s = cv::v_load(S + i), h = cv::v_load(H + i), w = cv::v_load(W + i);
      cv::v_float32x4 best = trunc;
      for (int k = 0; k < 3; ++k) {
        const cv::v_float32x4 vx = s - vax[k], vy = h - vay[k];
        const cv::v_float32x4 u = cv::v_min(cv::v_max(vx * vdx[k] + vy * vdy[k], zero), vlen[k]);
        const cv::v_float32x4 ex = vx - u * vdx[k], ey = vy - u * vdy[k];
        best = cv::v_min(best, cv::v_abs(cv::v_sqrt(ex * ex + ey * ey + w) - vrad[k]));
      }
      acc = cv::v_muladd(best, best, acc);
    }
    sum = cv::v_reduce_sum(acc);
  }
#endif
  for (; i < n; ++i) {
    float best = kTruncMm;
    for (int k = 0; k < 3; ++k) {
      const float vx = S[i] - ax[k], vy = H[i] - ay[k];
      const float u = std::clamp(vx * dx[k] + vy * dy[k], 0.f, len[k]);
      const float ex = vx - u * dx[k], ey = vy - u * dy[k];
      best = std::min(best, std::abs(std::sqrt(ex * ex + ey * ey + W[i]) - rad[k]));
    }
    sum += best * best;
  }
  return sum;
}

cv::Vec3d back_project(double x, double y, double z, const DepthAnglesParams& k) {
  return {(x - k.cx) * z / k.focal_px, (y - k.cy) * z / k.focal_px, z};
}

// Where the camera ray through pixel (x, y) meets the plane.
cv::Vec3d ray_on_plane(cv::Point2f px, const Plane3& pl, const DepthAnglesParams& k) {
  const cv::Vec3d ray((px.x - k.cx) / k.focal_px, (px.y - k.cy) / k.focal_px, 1);
  const double den = ray.dot(pl.normal);
  const double t = std::abs(den) > 1e-9 ? pl.point.dot(pl.normal) / den : pl.point[2];
  return ray * t;
}

// The in-plane unit direction of the image direction `dir` at pixel `px`.
cv::Vec3d plane_direction(cv::Point2f px, cv::Point2f dir, const Plane3& pl,
                          const DepthAnglesParams& k) {
  const cv::Vec3d a = ray_on_plane(px, pl, k), b = ray_on_plane(px + dir * 10.f, pl, k);
  cv::Vec3d d = b - a;
  d -= pl.normal * d.dot(pl.normal);
  const double n = cv::norm(d);
  return n > 1e-9 ? d / n : cv::Vec3d(0, 0, 0);
}

// The free-space term's look-ups: the height above the mid-plane of the surface seen at the pixel
// where a point of the finger's flexion plane (along the finger from `origin`, height above the
// mid-plane) projects; memoised on a 1 mm grid of the plane for one fit (a cell's pixel is its
// centre's; the searches revisit the same cells many times).
class FreeSpace {
 public:
  FreeSpace(const cv::Mat* depth, const Plane3& mid, const cv::Vec3d& origin,
            const cv::Vec3d& along, const DepthAnglesParams& p)
      : depth_(depth), mid_(mid), origin_(origin), along_(along), p_(p) {
    if (!depth_) return;
    Memo& m = memo();
    if (m.seen.empty()) {
      m.seen.assign(kCols * kRows, 0.f);
      m.stamp.assign(kCols * kRows, 0);
    }
    if (++m.gen == 0) {  // the stamps wrapped around: forget them all
      std::fill(m.stamp.begin(), m.stamp.end(), 0u);
      m.gen = 1;
    }
  }
  // free_space_weight's term for a model surface point at (a, top): the squared amount (beyond
  // 3 mm, truncated) by which it lies in front of the seen surface; no hand seen there counts the
  // truncation; outside the image nothing.
  double violation2(double a, double top) const {
    const double v = node(cvRound(a), cvRound(top), top);
    return v * v;
  }

 private:
  // The violation (beyond 3 mm, in [0, 8]) of a model point at height `top` against the surface
  // seen where grid node (a, t) projects; no hand seen there counts 8, outside the image 0.
  double node(int a, int t, double top) const {
    const int ia = a - kMinA, it = t - kMinTop;
    float seen;
    if (ia >= 0 && it >= 0 && ia < kCols && it < kRows) {
      Memo& m = memo();
      const size_t idx = static_cast<size_t>(it) * kCols + static_cast<size_t>(ia);
      if (m.stamp[idx] != m.gen) {
        m.seen[idx] = look_up(a, t);
        m.stamp[idx] = m.gen;
      }
      seen = m.seen[idx];
    } else {
      seen = look_up(a, t);
    }
    if (seen == kOutside) return 0;
    if (seen == kNoHand) return kTruncMm;
    return std::clamp<double>(top - seen - 3, 0, kTruncMm);
  }
  static constexpr int kMinA = -100, kCols = 260, kMinTop = -90, kRows = 240;
  static constexpr float kOutside = std::numeric_limits<float>::infinity();
  static constexpr float kNoHand = -std::numeric_limits<float>::infinity();
  struct Memo {
    std::vector<float> seen;
    std::vector<uint32_t> stamp;
    uint32_t gen = 0;
  };
  static Memo& memo() {
    thread_local Memo m;
    return m;
  }
  float look_up(double a, double top) const {
    const cv::Vec3d X = origin_ + along_ * a + mid_.normal * top;
    if (X[2] <= 1) return kOutside;
    const int x = cvRound(X[0] / X[2] * p_.focal_px + p_.cx);
    const int y = cvRound(X[1] / X[2] * p_.focal_px + p_.cy);
    if (x < 0 || y < 0 || x >= depth_->cols || y >= depth_->rows) return kOutside;
    const uint16_t d = depth_->at<uint16_t>(y, x);
    if (d == 0) return kNoHand;
    return static_cast<float>((back_project(x, y, d, p_) - mid_.point).dot(mid_.normal));
  }
  const cv::Mat* depth_;
  Plane3 mid_;
  cv::Vec3d origin_, along_;
  const DepthAnglesParams& p_;
};

// Compass (pattern) search along a set of directions (parameter steps): each direction in turn
// one step forwards or backwards while that lowers the cost; when none does, every step halves,
// until the steps are `min_scale` x their start. Parameters stay in [lo, hi].
template <size_t N, size_t D, class F>
double compass(std::array<double, N>& x, const std::array<std::array<double, N>, D>& dirs,
               const std::array<double, N>& lo, const std::array<double, N>& hi, double min_scale,
               double fx, const F& f) {
  for (double scale = 1; scale >= min_scale; scale *= 0.5) {
    for (bool moved = true; moved;) {
      moved = false;
      for (const auto& d : dirs)
        for (double sign : {scale, -scale}) {
          std::array<double, N> y;
          bool same = true;
          for (size_t k = 0; k < N; ++k) {
            y[k] = std::clamp(x[k] + sign * d[k], lo[k], hi[k]);
            same = same && y[k] == x[k];
          }
          if (same) continue;
          const double fy = f(y);
          if (fy < fx) {
            x = y;
            fx = fy;
            moved = true;
            break;
          }
        }
    }
  }
  return fx;
}

// The dense grids (the reference the fast search is tested against, `dense_search: true`):
// coupled base/offset, coarse then fine; then base and middle, coarse then fine with the offset.
template <class Total>
void dense_search(int f, const DepthAnglesParams& p, double R, const Total& total, double& bb,
                  double& bm, double& bt, double& bo) {
  const double mf = p.middle_factor, tf = p.top_factor;
  double best = 1e300;
  bb = 0, bo = 0;
  for (double b = -20; b <= 110; b += 2)
    for (double o = -R; o <= R + 1e-9; o += 2.5) {
      const double c = total(chain2(f, b, b * mf, b * mf * tf), o, true);
      if (c < best) best = c, bb = b, bo = o;
    }
  {
    const double b0 = bb, o0 = bo;
    best = total(chain2(f, bb, bb * mf, bb * mf * tf), bo);
    for (double b = b0 - 2; b <= b0 + 2; b += 0.5)
      for (double o = std::max(-R, o0 - 2.5); o <= std::min(R, o0 + 2.5) + 1e-9; o += 0.5) {
        const double c = total(chain2(f, b, b * mf, b * mf * tf), o);
        if (c < best) best = c, bb = b, bo = o;
      }
  }
  bm = bb * mf;
  if (p.fit_middle) {
    const double b0 = bb;
    best = total(chain2(f, bb, bm, bm * tf), bo, true);
    for (double b = b0 - 15; b <= b0 + 15; b += 1.5)
      for (double m = -10; m <= kMaxMiddle; m += 2.5) {
        const double c = total(chain2(f, b, m, m * tf), bo, true);
        if (c < best) best = c, bb = b, bm = m;
      }
    const double b1 = bb, m1 = bm;
    best = total(chain2(f, bb, bm, bm * tf), bo);
    for (double b = b1 - 1.5; b <= b1 + 1.5; b += 0.5)
      for (double m = m1 - 3; m <= std::min(kMaxMiddle, m1 + 3); m += 0.5)
        for (double o = std::max(-R, bo - 1); o <= std::min(R, bo + 1) + 1e-9; o += 0.5) {
          const double c = total(chain2(f, b, m, m * tf), o);
          if (c < best) best = c, bb = b, bm = m, bo = o;
        }
  }
  bt = bm * tf;
  if (p.fit_top) {  // the top joint alone, then the three together, locally
    const double m0 = bm;
    for (double t = m0 - 30; t <= m0 + 30; t += 1.5) {
      const double c = total(chain2(f, bb, bm, t), bo);
      if (c < best) best = c, bt = t;
    }
    const double b1 = bb, m1 = bm, t1 = bt;
    for (double b = b1 - 1.5; b <= b1 + 1.5; b += 0.75)
      for (double m = m1 - 3; m <= m1 + 3; m += 1)
        for (double t = t1 - 3; t <= t1 + 3; t += 1) {
          const double c = total(chain2(f, b, m, t), bo);
          if (c < best) best = c, bb = b, bm = m, bt = t;
        }
  }
}

// The fast search (the default): the dense search's stages on coarser grids over fewer points,
// each grid's best cell refined by compass search on all points, within the dense search's
// bounds.
template <class Total>
void fast_search(int f, const DepthAnglesParams& p, double R, const Total& total, double& bb,
                 double& bm, double& bt, double& bo) {
  const double mf = p.middle_factor, tf = p.top_factor;
  constexpr double kMinScale = 1.0 / 16;  // the compass steps end at 1/16 of their start
  const double so = std::max(R / 4, 1.0);
  // Coupled: the base every 5 degrees and the offset every R/2, then both by compass search (all
  // on the coarse points).
  {
    const double ob = std::max(R / 2, 0.5);
    double best = 1e300;
    bb = 0, bo = 0;
    for (double b = -20; b <= 110; b += 5) {
      const Chain2 ch = chain2(f, b, b * mf, b * mf * tf);
      for (double o = -R; o <= R + 1e-9; o += ob) {
        const double c = total(ch, o, true);
        if (c < best) best = c, bb = b, bo = o;
      }
    }
    const auto coupled = [&](const std::array<double, 2>& y) {
      return total(chain2(f, y[0], y[0] * mf, y[0] * mf * tf), y[1], true);
    };
    std::array<double, 2> x{bb, bo};
    const std::array<std::array<double, 2>, 2> dirs{{{5.0, 0.0}, {0.0, so}}};
    compass(x, dirs, {-22.0, -R}, {112.0, R}, kMinScale, coupled(x), coupled);
    bb = x[0];
    bo = x[1];
  }
  bm = bb * mf;
  double best = total(chain2(f, bb, bm, bm * tf), bo);
  if (p.fit_middle) {
    // The base within 15 degrees of the coupled fit every 5, the middle every 10; then all three
    // by compass search from the grid's best cell or the coupled fit, whichever is lower. Base and
    // middle trade against each other along a ridge (the same tip direction): that diagonal is a
    // direction of its own. Bounds as the dense grids': the base within 16.5 degrees of the
    // coupled fit, the offset within 1 mm.
    const double b0 = bb, m0 = bm, o0 = bo;
    double cbest = 1e300, gb = b0, gm = m0;
    for (double b = b0 - 15; b <= b0 + 15 + 1e-9; b += 5)
      for (double m = -10; m <= kMaxMiddle; m += 10) {
        const double c = total(chain2(f, b, m, m * tf), o0, true);
        if (c < cbest) cbest = c, gb = b, gm = m;
      }
    const auto full = [&](const std::array<double, 3>& y) {
      return total(chain2(f, y[0], y[1], y[1] * tf), y[2]);
    };
    std::array<double, 3> x{gb, gm, o0};
    double fx = full(x);
    if (best < fx) x = {b0, m0, o0}, fx = best;
    const std::array<std::array<double, 3>, 4> dirs{
        {{2.5, 0.0, 0.0}, {0.0, 5.0, 0.0}, {2.5, -2.5, 0.0}, {0.0, 0.0, so / 2}}};
    best = compass(x, dirs, {b0 - 16.5, -10.0, std::max(-R, o0 - 1)},
                   {b0 + 16.5, kMaxMiddle, std::min(R, o0 + 1)}, kMinScale, fx, full);
    bb = x[0];
    bm = x[1];
    bo = x[2];
  }
  bt = bm * tf;
  if (p.fit_top) {  // the three joints, the top from the coupling
    const auto all = [&](const std::array<double, 3>& y) {
      return total(chain2(f, y[0], y[1], y[2]), bo);
    };
    std::array<double, 3> x{bb, bm, bt};
    const std::array<std::array<double, 3>, 3> dirs{
        {{1.5, 0.0, 0.0}, {0.0, 3.0, 0.0}, {0.0, 0.0, 15.0}}};
    compass(x, dirs, {kMinBase, -10.0, -90.0}, {kMaxBase, kMaxMiddle, 120.0}, kMinScale / 4, best,
            all);
    bb = x[0];
    bm = x[1];
    bt = x[2];
  }
}

}  // namespace

namespace {
// Trimmed least squares z = a x + b y + c from `abc`: the band around the plane narrows through
// `bands`; a step with fewer than 3 points (or a singular system) keeps the last plane.
void trimmed_plane(const std::vector<cv::Vec3d>& pts, std::initializer_list<double> bands,
                   cv::Vec3d& abc) {
  for (double band : bands) {
    cv::Matx33d ata = cv::Matx33d::zeros();
    cv::Vec3d atb(0, 0, 0);
    int n = 0;
    for (const auto& p : pts) {
      if (std::abs(p[2] - (abc[0] * p[0] + abc[1] * p[1] + abc[2])) > band) continue;
      const cv::Vec3d r(p[0], p[1], 1);
      ata += r * r.t();
      atb += r * p[2];
      ++n;
    }
    if (n < 3) break;
    cv::Vec3d x;
    if (!cv::solve(ata, atb, x, cv::DECOMP_CHOLESKY)) break;
    abc = x;
  }
}

double median_z(const std::vector<cv::Vec3d>& pts) {
  std::vector<double> z;
  z.reserve(pts.size());
  for (const auto& p : pts) z.push_back(p[2]);
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  return z[z.size() / 2];
}

}  // namespace

std::optional<Plane3> fit_palm_plane(const std::vector<cv::Vec3d>& pts, double behind_mm) {
  if (pts.size() < 3) return std::nullopt;
  // Start from the median depth, then trimmed least squares: fingers curled in front of the palm
  // and the rounded palm edge are dropped as the band narrows.
  cv::Vec3d abc(0, 0, median_z(pts));
  trimmed_plane(pts, {10.0, 6.0, 4.0, 3.0}, abc);
  // Fingers folded into the palm can cover most of the disc: the median and the plane then lie
  // on them (lateral_bend's fist, seed 1: the base joints 25 mm behind the mid-plane) and a large
  // part of the pixels, the palm, lies well behind. The palm is the surface behind: while at
  // least kBehindShare of the pixels lie more than `behind_mm` behind the plane, the fit restarts
  // from those alone and is then refined on all pixels (at most 3 times).
  constexpr double kBehindShare = 0.15;
  for (int it = 0; behind_mm > 0 && it < 3; ++it) {
    std::vector<cv::Vec3d> behind;
    for (const auto& p : pts)
      if (p[2] - (abc[0] * p[0] + abc[1] * p[1] + abc[2]) > behind_mm) behind.push_back(p);
    if (behind.size() < 3 ||
        static_cast<double>(behind.size()) < kBehindShare * static_cast<double>(pts.size()))
      break;
    cv::Vec3d back(0, 0, median_z(behind));
    trimmed_plane(behind, {10.0, 6.0, 4.0}, back);
    trimmed_plane(pts, {6.0, 4.0, 3.0}, back);
    abc = back;
  }
  Plane3 pl;
  pl.normal = cv::normalize(cv::Vec3d(abc[0], abc[1], -1));
  pl.point = {0, 0, abc[2]};
  return pl;
}

std::optional<hf::synth::FingerAngles> fit_finger_flexion(int f, const std::vector<cv::Vec3d>& pts,
                                                          const Plane3& mid,
                                                          const DepthAnglesParams& p,
                                                          const cv::Vec3d* axis_hint,
                                                          const cv::Mat* depth) {
  if (f < 1 || f >= kFingers || static_cast<int>(pts.size()) < std::max(3, p.min_points))
    return std::nullopt;
  const cv::Vec3d n = mid.normal;
  // In-plane coordinates: a basis (e1, e2) of the mid-plane.
  cv::Vec3d e1 = cv::Vec3d(1, 0, 0) - n * n[0];
  e1 = cv::normalize(e1);
  const cv::Vec3d e2 = n.cross(e1);
  std::vector<cv::Vec2d> q(pts.size());
  std::vector<double> h(pts.size());
  cv::Vec2d mean(0, 0);
  for (size_t i = 0; i < pts.size(); ++i) {
    const cv::Vec3d r = pts[i] - mid.point;
    h[i] = r.dot(n);
    q[i] = {r.dot(e1), r.dot(e2)};
    mean += q[i];
  }
  mean *= 1.0 / static_cast<double>(pts.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& v : q) {
    const cv::Vec2d d = v - mean;
    sxx += d[0] * d[0];
    sxy += d[0] * d[1];
    syy += d[1] * d[1];
  }
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  const double l1 = tr / 2 + std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l2 = tr - l1;
  cv::Vec2d u;
  const double mn = cv::norm(mean);
  const cv::Vec2d hint =
      axis_hint ? cv::Vec2d(axis_hint->dot(e1), axis_hint->dot(e2)) : cv::Vec2d(0, 0);
  if (cv::norm(hint) > 1e-6) {
    u = hint / cv::norm(hint);
  } else if (l1 > 3 * std::max(l2, 1e-9) && (std::abs(sxy) > 1e-12 || sxx != syy)) {
    u = std::abs(sxy) > 1e-12 ? cv::Vec2d(sxy, l1 - sxx)
                              : (sxx >= syy ? cv::Vec2d(1, 0) : cv::Vec2d(0, 1));
    u = cv::normalize(u);
    if (u.dot(mean) < 0) u = -u;
  } else if (mn > 1e-9) {
    u = mean / mn;  // a finger seen end-on: radial from the palm centre
  } else {
    return std::nullopt;
  }
  const cv::Vec2d v(-u[1], u[0]);
  const auto& dims = hf::synth::default_dimensions();
  const double splay = dims.rest_splay[f] * kDeg;
  const double base_along =
      dims.base_joint[f][0] * std::sin(splay) + dims.base_joint[f][1] * std::cos(splay);
  const double w0 = mean.dot(v);
  Cloud s;
  const size_t step = std::max<size_t>(1, (pts.size() + p.max_points - 1) / p.max_points);
  for (size_t i = 0; i < pts.size(); i += step) {
    const double w = q[i].dot(v) - w0;
    s.push(q[i].dot(u) - base_along, h[i], w * w);
  }
  // Free space: the model's surface (its axis samples' tops, towards the camera) must not lie in
  // front of what the camera sees at that pixel: the seen surface farther away (or no hand there)
  // costs the violation beyond 3 mm, truncated, times free_space_weight.
  const bool free_space =
      depth && !depth->empty() && p.free_space_weight > 0 && p.palm_facing_camera;
  const cv::Vec3d along3 = e1 * u[0] + e2 * u[1];
  const cv::Vec3d origin3 = mid.point + along3 * base_along + (e1 * v[0] + e2 * v[1]) * w0;
  FreeSpace fs(free_space ? depth : nullptr, mid, origin3, along3, p);
  // The coarse grids use every k-th point, scaled to the full count.
  const auto subsample = [&](size_t count) {
    Cloud c;
    const size_t k = std::max<size_t>(1, (s.size() + count - 1) / count);
    for (size_t i = 0; i < s.size(); i += k) c.push(s.s[i], s.h[i], s.w2[i]);
    return c;
  };
  const Cloud sc = subsample(p.dense_search ? kCoarsePoints : kFastCoarsePoints);
  const double scale = static_cast<double>(s.size()) / static_cast<double>(sc.size());
  const auto total_data = [&](const Chain2& c, double o, bool coarse = false) {
    const double sum = coarse ? cost(sc, c, o) * scale : cost(s, c, o);
    if (!free_space) return sum;
    double viol = 0;
    // Samples every 4 mm along the axis (the fast search's coarse grids: every 8, weighted x2).
    const double fstep = coarse && !p.dense_search ? 8 : 4;
    for (int k = 0; k < 3; ++k)
      for (double t = 2; t < c.len[k]; t += fstep) {
        const cv::Vec2d a = c.a[k] + c.d[k] * t;
        viol += fs.violation2(a[0] + o, a[1] + c.rad[k]);
      }
    return sum + p.free_space_weight * viol * (fstep / 4);
  };
  // The thesis' coupling (middle = middle_factor x base) as a soft prior on the middle joint.
  const auto total = [&](const Chain2& c, double o, bool coarse = false) {
    const double dm = c.bend[1] - p.middle_factor * c.bend[0];
    return total_data(c, o, coarse) + p.coupling_weight * dm * dm;
  };
  const double R = std::max(0.0, p.offset_search_mm);
  double bb = 0, bm = 0, bt = 0, bo = 0;
  if (p.dense_search)
    dense_search(f, p, R, total, bb, bm, bt, bo);
  else
    fast_search(f, p, R, total, bb, bm, bt, bo);
  const double rms = std::sqrt(cost(s, chain2(f, bb, bm, bt), bo) / static_cast<double>(s.size()));
  // A poor fit, or one at the middle joint's limit (a curled finger's knuckles fitted by a finger
  // folded back on itself), is no measurement: the caller falls back to Algorithms 8-10.
  if (rms > p.max_rms_mm || bm >= kMaxMiddle - 1) return std::nullopt;
  return hf::synth::FingerAngles{0, bb, bm, bt};
}

NodeSpec DepthAngles::spec() {
  return SpecBuilder<DepthAngles>("lack_depth_angles", "joints")
      .summary(
          "Finger flexion fitted to the depth of each finger's pixels (finger model on the palm "
          "plane); abduction, thumb and hidden fingers by Algorithms 8-10; median filter.")
      .reference("Lack 2014, Sec. 3.5 (Algorithms 8-10 replaced for the flexion)")
      .input<NumberedFingers>("fingers", "numbered fingers with the palm")
      .optional_input<FingerClusters>("clusters",
                                      "the pixels of each finger (matched by the fingertip)")
      .optional_input<cv::Mat>("depth", "16UC1 depth in mm (without it: Algorithms 8-10)")
      .output<hf::synth::HandAngles>("angles",
                                     "joint angles (degrees) for hand_model_render; the last "
                                     "estimate (at first the open hand) while there is no hand")
      .output<HandPoseEstimate>("estimate", "palm, fingers, 3D points and angles of the frame")
      .param(&Params::depth_fit, "depth_fit",
             "fit the flexion to the depth (false: Algorithms 8-10 alone, as lack_joint_angles)")
      .param(&Params::focal_px, "focal_px", "focal length (px)", 1, 10000)
      .param(&Params::cx, "cx", "principal point x (px)", -10000, 10000)
      .param(&Params::cy, "cy", "principal point y (px)", -10000, 10000)
      .param(&Params::thumb_offset_deg, "thumb_offset_deg", "added to the thumb's theta1", -180,
             180)
      .param(&Params::middle_factor, "middle_factor",
             "coupled search: theta3 = this x theta2 (thesis: 0.9)", 0, 2)
      .param(&Params::top_factor, "top_factor", "theta4 = this x theta3", 0, 2)
      .param(&Params::fit_middle, "fit_middle",
             "fit theta3 independently of theta2 (false: the coupling alone)")
      .param(&Params::palm_facing_camera, "palm_facing_camera",
             "flexion bends towards the camera (false: away, the back of the hand seen)")
      .param(&Params::palm_half_thickness_mm, "palm_half_thickness_mm",
             "seen palm surface to the mid-plane of the base joints (mm)", 0, 100)
      .param(&Params::offset_search_mm, "offset_search_mm",
             "searched shift of the base joint along the finger (mm)", 0, 50)
      .param(&Params::min_points, "min_points",
             "fewer depth pixels on a finger: Algorithms 8-10 for it", 3, 100000)
      .param(&Params::max_points, "max_points", "pixels per finger used by the fit (subsampled)",
             10, 100000)
      .param(&Params::match_px, "match_px",
             "a cluster belongs to a numbered finger when their tips are this close (px)", 0, 1000)
      .param(&Params::hidden_from_depth, "hidden_from_depth",
             "fit hidden fingers to the depth along their last seen line (false: Alg. 9/10)")
      .param(&Params::corridor_mm, "corridor_mm",
             "hidden finger: pixels this close to its line in the palm plane (mm)", 1, 100)
      .param(&Params::raised_mm, "raised_mm",
             "hidden finger: inside the palm circle, pixels this far in front of the palm (mm)", 0,
             100)
      .param(&Params::fit_top, "fit_top",
             "fit theta4 as well (false: theta4 = top_factor x theta3)")
      .param(&Params::max_rms_mm, "max_rms_mm",
             "a fit whose rms point distance is larger is rejected (Algorithms 8-10 instead)", 0,
             100)
      .param(&Params::free_space_weight, "free_space_weight",
             "weight of the model surface lying in front of the seen depth (0 = off)", 0, 1000)
      .param(&Params::median_window, "median_window", "median over this many frames (1 = off)", 1,
             99)
      .param(&Params::coupling_weight, "coupling_weight",
             "prior towards the coupling: + this x (theta3 - middle_factor x theta2)^2 in the cost",
             0, 1000)
      .param(&Params::remember_extension, "remember_extension",
             "a hidden finger's line is remembered from frames where its joint -> tip reaches "
             "this x the model finger's length (0 = every frame)",
             0, 1.5)
      .param(&Params::palm_behind_mm, "palm_behind_mm",
             "the palm plane restarts from the disc pixels lying more than this behind it while "
             "they are >= 15 % of the disc (fingers folded over the palm); 0 = off",
             0, 100)
      .param(&Params::dense_search, "dense_search",
             "dense grid search (5-8x slower; the reference of the default coarse grids + "
             "compass search)")
      .example(
          "- id: angles\n  type: lack_depth_angles\n  inputs: { fingers: kalman.fingers, "
          "clusters: clusters.clusters, depth: camera.depth }")
      .build();
}

void DepthAngles::corridor(const cv::Mat& depth, const PalmCircle& palm, const Plane3& seen,
                           const Plane3& mid, int f, std::vector<cv::Vec3d>& out) const {
  out.clear();
  const double zp = palm.depth_mm;
  const double k = p_.focal_px / zp;  // px per mm at the palm
  const cv::Point2f dir = seen_[f].dir, perp(-dir.y, dir.x);
  const cv::Point2f j = palm.center + seen_[f].offset_mm * static_cast<float>(k);
  const double t0 = -15 * k, t1 = 100 * k, lw = (p_.corridor_mm + 6) * k;
  cv::Rect box;
  for (double t : {t0, t1})
    for (double l : {-lw, lw}) {
      const cv::Point2f c = j + dir * static_cast<float>(t) + perp * static_cast<float>(l);
      const cv::Rect r(cvFloor(c.x), cvFloor(c.y), 2, 2);
      box = box.area() ? (box | r) : r;
    }
  box &= cv::Rect(0, 0, depth.cols, depth.rows);
  const cv::Vec3d j3 = ray_on_plane(j, mid, p_);
  const cv::Vec3d axis = plane_direction(j, dir, mid, p_);
  const double r2 = static_cast<double>(palm.radius) * palm.radius;
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) {
      const uint16_t d = depth.at<uint16_t>(y, x);
      if (d == 0 || d < zp - 200 || d > zp + 40) continue;  // holes, background
      const cv::Point2f q = cv::Point2f(static_cast<float>(x), static_cast<float>(y)) - j;
      const double t = q.dot(dir), l = q.dot(perp);
      if (t < t0 || t > t1 || std::abs(l) > lw) continue;
      const cv::Vec3d P = back_project(x, y, d, p_);
      cv::Vec3d r = P - j3;
      r -= mid.normal * r.dot(mid.normal);
      r -= axis * r.dot(axis);
      if (cv::norm(r) > p_.corridor_mm) continue;
      const double raised = (P - seen.point).dot(seen.normal);
      const double dx = x - palm.center.x, dy = y - palm.center.y;
      if (raised < p_.raised_mm && dx * dx + dy * dy <= r2) continue;  // the palm itself
      out.push_back(P);
    }
}

void DepthAngles::process(ProcessContext& ctx) {
  const NumberedFingers* nf = ctx.get<NumberedFingers>("fingers");
  if (!nf || !nf->initialised) {
    history_.clear();
    ctx.emit("angles", held_);
    return;
  }
  JointAnglesParams jp;
  jp.focal_px = p_.focal_px;
  jp.cx = p_.cx;
  jp.cy = p_.cy;
  jp.thumb_offset_deg = p_.thumb_offset_deg;
  jp.middle_factor = p_.middle_factor;
  jp.top_factor = p_.top_factor;
  HandPoseEstimate e = estimate_pose(*nf, jp);

  const cv::Mat* depth = ctx.get<cv::Mat>("depth");
  const FingerClusters* cl = ctx.get<FingerClusters>("clusters");
  if (p_.depth_fit && depth && !depth->empty()) {
    check_mat(*depth, CV_16UC1, "lack_depth_angles input 'depth'");
    const PalmCircle& palm = nf->palm;
    const double zp = palm.depth_mm;
    // The palm plane from the depth pixels of the palm disc (inner 80 %).
    std::vector<cv::Vec3d> disc;
    const int r = static_cast<int>(palm.radius * 0.8f);
    const int cxp = cvRound(palm.center.x), cyp = cvRound(palm.center.y);
    for (int y = std::max(0, cyp - r); y <= std::min(depth->rows - 1, cyp + r); y += 2)
      for (int x = std::max(0, cxp - r); x <= std::min(depth->cols - 1, cxp + r); x += 2) {
        if ((x - cxp) * (x - cxp) + (y - cyp) * (y - cyp) > r * r) continue;
        const uint16_t d = depth->at<uint16_t>(y, x);
        if (d == 0 || std::abs(d - zp) > 40) continue;
        disc.push_back(back_project(x, y, d, p_));
      }
    const std::optional<Plane3> seen = fit_palm_plane(disc, p_.palm_behind_mm);
    if (seen && zp > 0) {
      Plane3 mid;
      const cv::Vec3d surface_centre = ray_on_plane(palm.center, *seen, p_);
      mid.point = surface_centre - seen->normal * p_.palm_half_thickness_mm;
      mid.normal = p_.palm_facing_camera ? seen->normal : -seen->normal;
      std::vector<bool> used(cl ? cl->clusters.size() : 0, false);
      std::vector<cv::Vec3d> pts;
      for (int f = 1; f < kFingers; ++f) {
        const NumberedFinger& g = nf->finger[f];
        if (!g.visible) {
          if (p_.hidden_from_depth && seen_[f].valid) {
            corridor(*depth, palm, *seen, mid, f, pts);
            const cv::Vec3d axis = plane_direction(
                palm.center + seen_[f].offset_mm * static_cast<float>(p_.focal_px / zp),
                seen_[f].dir, mid, p_);
            if (const auto a = fit_finger_flexion(f, pts, mid, p_, &axis, depth)) {
              e.angles.finger[f].base = a->base;
              e.angles.finger[f].middle = a->middle;
              e.angles.finger[f].top = a->top;
            }
          }
          continue;
        }
        const cv::Point2f dir = g.tip - g.joint;
        const float dn = std::hypot(dir.x, dir.y);
        // The line a hidden finger is searched along later: kept from a finger seen extended
        // (joint -> tip at least remember_extension x the model finger's length, at the palm's
        // depth); a bending finger's short, foreshortened chord points elsewhere (the first line
        // seen is kept until then).
        const auto& dims = hf::synth::default_dimensions();
        const double full_mm = dims.length[f][0] + dims.length[f][1] + dims.length[f][2];
        if (dn > 1 &&
            (!seen_[f].valid || dn * zp / p_.focal_px >= p_.remember_extension * full_mm)) {
          seen_[f].valid = true;
          seen_[f].offset_mm = (g.joint - palm.center) * static_cast<float>(zp / p_.focal_px);
          seen_[f].dir = dir / dn;
        }
        int best = -1;
        double bd = p_.match_px;
        for (size_t i = 0; cl && i < cl->clusters.size(); ++i) {
          const double d = cv::norm(cl->clusters[i].tip - g.tip);
          if (!used[i] && d <= bd) bd = d, best = static_cast<int>(i);
        }
        if (best < 0) continue;
        used[best] = true;
        pts.clear();
        for (const cv::Point& px : cl->clusters[best].points) {
          if (px.x < 0 || px.y < 0 || px.x >= depth->cols || px.y >= depth->rows) continue;
          const uint16_t d = depth->at<uint16_t>(px.y, px.x);
          if (d == 0 || d < zp - 200 || d > zp + 40) continue;  // holes, background
          pts.push_back(back_project(px.x, px.y, d, p_));
        }
        if (const auto a = fit_finger_flexion(f, pts, mid, p_, nullptr, depth)) {
          e.angles.finger[f].base = a->base;
          e.angles.finger[f].middle = a->middle;
          e.angles.finger[f].top = a->top;
        }
      }
    }
  }

  median_filter(history_, p_.median_window, e.angles);
  held_ = e.angles;
  ctx.emit("angles", e.angles);
  ctx.emit("estimate", std::move(e));
}

HF_REGISTER_NODE(DepthAngles)

}  // namespace hf::lack
