// lack_depth_angles' finger fit (fit_finger_flexion, nodes/joints/lack_depth_angles.hpp): the
// model finger's three capsules in its flexion plane, the truncated point-to-surface cost (float
// SIMD), the free-space term against the seen depth, and the searches over base, middle (and top)
// flexion and the base joint's offset along the finger (dense grids, or coarse grids refined by
// compass search). The finger model is the node's (finger_lists(p)), not the renderer's table.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>

#include <opencv2/core/hal/intrin.hpp>

#include "nodes/joints/depth_geometry.hpp"
#include "nodes/joints/lack_depth_angles.hpp"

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

Chain2 chain2(const hf::synth::HandDimensions& dims, int f, double b, double m, double t) {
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
void dense_search(const hf::synth::HandDimensions& dims, int f, const DepthAnglesParams& p,
                  double R, const Total& total, double& bb, double& bm, double& bt, double& bo) {
  const double mf = p.middle_factor, tf = p.top_factor;
  double best = 1e300;
  bb = 0, bo = 0;
  for (double b = -20; b <= 110; b += 2)
    for (double o = -R; o <= R + 1e-9; o += 2.5) {
      const double c = total(chain2(dims, f, b, b * mf, b * mf * tf), o, true);
      if (c < best) best = c, bb = b, bo = o;
    }
  {
    const double b0 = bb, o0 = bo;
    best = total(chain2(dims, f, bb, bb * mf, bb * mf * tf), bo);
    for (double b = b0 - 2; b <= b0 + 2; b += 0.5)
      for (double o = std::max(-R, o0 - 2.5); o <= std::min(R, o0 + 2.5) + 1e-9; o += 0.5) {
        const double c = total(chain2(dims, f, b, b * mf, b * mf * tf), o);
        if (c < best) best = c, bb = b, bo = o;
      }
  }
  bm = bb * mf;
  if (p.fit_middle) {
    const double b0 = bb;
    best = total(chain2(dims, f, bb, bm, bm * tf), bo, true);
    for (double b = b0 - 15; b <= b0 + 15; b += 1.5)
      for (double m = -10; m <= kMaxMiddle; m += 2.5) {
        const double c = total(chain2(dims, f, b, m, m * tf), bo, true);
        if (c < best) best = c, bb = b, bm = m;
      }
    const double b1 = bb, m1 = bm;
    best = total(chain2(dims, f, bb, bm, bm * tf), bo);
    for (double b = b1 - 1.5; b <= b1 + 1.5; b += 0.5)
      for (double m = m1 - 3; m <= std::min(kMaxMiddle, m1 + 3); m += 0.5)
        for (double o = std::max(-R, bo - 1); o <= std::min(R, bo + 1) + 1e-9; o += 0.5) {
          const double c = total(chain2(dims, f, b, m, m * tf), o);
          if (c < best) best = c, bb = b, bm = m, bo = o;
        }
  }
  bt = bm * tf;
  if (p.fit_top) {  // the top joint alone, then the three together, locally
    const double m0 = bm;
    for (double t = m0 - 30; t <= m0 + 30; t += 1.5) {
      const double c = total(chain2(dims, f, bb, bm, t), bo);
      if (c < best) best = c, bt = t;
    }
    const double b1 = bb, m1 = bm, t1 = bt;
    for (double b = b1 - 1.5; b <= b1 + 1.5; b += 0.75)
      for (double m = m1 - 3; m <= m1 + 3; m += 1)
        for (double t = t1 - 3; t <= t1 + 3; t += 1) {
          const double c = total(chain2(dims, f, b, m, t), bo);
          if (c < best) best = c, bb = b, bm = m, bt = t;
        }
  }
}

// The fast search (the default): the dense search's stages on coarser grids over fewer points,
// each grid's best cell refined by compass search on all points, within the dense search's
// bounds.
template <class Total>
void fast_search(const hf::synth::HandDimensions& dims, int f, const DepthAnglesParams& p, double R,
                 const Total& total, double& bb, double& bm, double& bt, double& bo) {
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
      const Chain2 ch = chain2(dims, f, b, b * mf, b * mf * tf);
      for (double o = -R; o <= R + 1e-9; o += ob) {
        const double c = total(ch, o, true);
        if (c < best) best = c, bb = b, bo = o;
      }
    }
    const auto coupled = [&](const std::array<double, 2>& y) {
      return total(chain2(dims, f, y[0], y[0] * mf, y[0] * mf * tf), y[1], true);
    };
    std::array<double, 2> x{bb, bo};
    const std::array<std::array<double, 2>, 2> dirs{{{5.0, 0.0}, {0.0, so}}};
    compass(x, dirs, {-22.0, -R}, {112.0, R}, kMinScale, coupled(x), coupled);
    bb = x[0];
    bo = x[1];
  }
  bm = bb * mf;
  double best = total(chain2(dims, f, bb, bm, bm * tf), bo);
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
        const double c = total(chain2(dims, f, b, m, m * tf), o0, true);
        if (c < cbest) cbest = c, gb = b, gm = m;
      }
    const auto full = [&](const std::array<double, 3>& y) {
      return total(chain2(dims, f, y[0], y[1], y[1] * tf), y[2]);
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
      return total(chain2(dims, f, y[0], y[1], y[2]), bo);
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
  const hf::synth::HandDimensions dims = finger_model(finger_lists(p));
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
    dense_search(dims, f, p, R, total, bb, bm, bt, bo);
  else
    fast_search(dims, f, p, R, total, bb, bm, bt, bo);
  const double rms =
      std::sqrt(cost(s, chain2(dims, f, bb, bm, bt), bo) / static_cast<double>(s.size()));
  // A poor fit, or one at the middle joint's limit (a curled finger's knuckles fitted by a finger
  // folded back on itself), is no measurement: the caller falls back to Algorithms 8-10.
  if (rms > p.max_rms_mm || bm >= kMaxMiddle - 1) return std::nullopt;
  return hf::synth::FingerAngles{0, bb, bm, bt};
}

}  // namespace hf::lack
