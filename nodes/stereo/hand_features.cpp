#include "nodes/stereo/hand_features.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#ifdef __x86_64__
#include <immintrin.h>
#endif
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"
#include "nodes/skin/bit_image.hpp"
#include "nodes/skin/convexity.hpp"
#include "nodes/types/cpu.hpp"

namespace hf::nodes {

NodeSpec HandFeatures::spec() {
  return SpecBuilder<HandFeatures>("hand_features", "stereo")
      .summary(
          "Fingertips (finger ends between deep convexity defects, or the paper's hull-vertex "
          "means), palm centre (distance transform inside the defects' box) and thumb/middle "
          "labels of one view.")
      .reference("Ng, Tan, Wong, Sec. III-C (Fig. 4) and III-D (thumb, middle fingertip)")
      .input<HandContour>("contour", "hand contour of one view")
      .output<HandFeatures2D>("features", "tips, defects, palm centre, labels")
      .param(&Params::defect_depth_px, "defect_depth_px", "defects shallower than this are noise",
             0, 1000)
      .param(&Params::tip_spread_ratio, "tip_spread_ratio",
             "a tip's hull vertices lie within this many palm radii of their mean", 0, 100)
      .param(&Params::tip_distance_ratio, "tip_distance_ratio",
             "a tip lies farther than this many palm radii from the palm centre", 0, 100)
      .param(&Params::plateau_px, "plateau_px",
             "palm centre: centroid of the distance values within this of the maximum (px)", 0, 100)
      .param(&Params::notch_fill_px, "notch_fill_px",
             "palm centre: fill convexity defects up to this deep (px; 0 = none) first", 0, 1000)
      .param(&Params::distal_ratio, "distal_ratio",
             "tip: apex: re-aim the finger axis at the contour points within this many palm radii "
             "of the apex (a bent finger's end; 0 = the whole finger's axis)",
             0, 10)
      .param(&Params::closed_middle, "closed_middle",
             "fewer than 3 tips (closed fingers): middle = the finger end farthest from the palm")
      .choice(&Params::tip, "tip",
              "fingertip: apex (the finger end along its axis) or hull_mean (the paper's)",
              {"apex", "hull_mean"})
      .parallel()
      .example(
          "- id: features_left\n  type: hand_features\n  inputs: { contour: "
          "contour_left.contour }\n  params: { defect_depth_px: 20 }")
      .build();
}

namespace {

constexpr uint16_t kFar = 65535;  // no background in the column (saturates there)

// g(x, y): the distance from (x, y) to the nearest background pixel of column x (0 on background;
// outside the image counts as foreground, as in OpenCV; kFar when the column has none), 16 bits
// (an image is far less than 65535 rows high). Plain loops, which the compiler vectorises: built
// for AVX2 (16 columns per operation) and the baseline, chosen at load time.
__attribute__((target_clones("avx2", "default"))) void column_distances(const cv::Mat& fill,
                                                                        cv::Mat& g) {
  const int w = fill.cols, h = fill.rows;
  g.create(h, w, CV_16U);
  for (int y = 0; y < h; ++y) {  // downward: distance to the nearest background above or here
    const uint8_t* f = fill.ptr<uint8_t>(y);
    uint16_t* gr = g.ptr<uint16_t>(y);
    if (y == 0) {
      for (int x = 0; x < w; ++x) gr[x] = f[x] == 0 ? 0 : kFar;
      continue;
    }
    const uint16_t* up = g.ptr<uint16_t>(y - 1);
    for (int x = 0; x < w; ++x) {
      const uint16_t u = up[x];
      const uint16_t next = u == kFar ? kFar : static_cast<uint16_t>(u + 1);  // kFar stays
      gr[x] = f[x] == 0 ? 0 : next;
    }
  }
  for (int y = h - 2; y >= 0; --y) {  // upward: or below
    uint16_t* gr = g.ptr<uint16_t>(y);
    const uint16_t* down = g.ptr<uint16_t>(y + 1);
    for (int x = 0; x < w; ++x) {
      const uint16_t u = down[x];
      const uint16_t next = u == kFar ? kFar : static_cast<uint16_t>(u + 1);
      gr[x] = std::min(gr[x], next);
    }
  }
}

#ifdef HF_X86_AVX2
// The squared distances of n columns of one row as the direct minimum over the roots q of
// (x - q)^2 + g(q)^2, 8 columns at a time: q goes outwards from x, dx = |x - q| = 0, 1, 2, ...,
// until dx^2 reaches every column's best so far (no farther root can be smaller). g2: g(q)^2 from
// `pad` columns before the first to pad + 8 after the last (2^30 outside the image: no root
// there); pad >= every column's g, which bounds its dx. The same integers as the envelope, with
// no data-dependent branch per root (the envelope's stack pops mispredict: ~30 cycles per root).
__attribute__((target("avx2"))) void row_direct_avx2(const int32_t* g2, int pad, int n,
                                                     float* out) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  for (int i = 0; i < n; i += 8) {
    const int32_t* c = g2 + pad + i;
    __m256i best = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c));
    // Lanes past the last column: 0, so they never keep the loop going.
    best = _mm256_and_si256(best, _mm256_cmpgt_epi32(_mm256_set1_epi32(n - i), lane));
    for (int dx = 1;; ++dx) {
      const __m256i d2 = _mm256_set1_epi32(dx * dx);
      if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(best, d2)) == 0) break;
      const __m256i l = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c - dx));
      const __m256i r = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + dx));
      best = _mm256_min_epi32(best, _mm256_add_epi32(_mm256_min_epi32(l, r), d2));
    }
    alignas(32) float o[8];
    _mm256_store_ps(o, _mm256_cvtepi32_ps(best));
    std::copy(o, o + std::min(8, n - i), out + i);
  }
}
#endif

// The lower envelope of the parabolas (x - q)^2 + g(q)^2 along one row (Felzenszwalb and
// Huttenlocher), evaluated at the columns [x0, x1): the squared Euclidean distances there, as
// floats (what the square roots take). Only the roots q within D = max g over [x0, x1) of those
// columns can be a minimum there (d(x) <= g(x) <= D, and the minimising q lies within d(x) of x),
// so the envelope is built over that range alone. With AVX2 the same minima come from
// row_direct_avx2 (about 3x faster on the palm boxes), unless a column in reach has no
// background (kFar) or is 2^14 or more from it (its g^2 would overflow the 32-bit lanes).
class RowEnvelope {
 public:
  explicit RowEnvelope(int w) : v_(w), z_(w + 1), f2_(w) {}
  void run(const uint16_t* gr, int x0, int x1, float* out) {
    const int w = static_cast<int>(f2_.size());
    int reach = 0;
    for (int x = x0; x < x1; ++x) reach = std::max(reach, int(gr[x]));
    const int lo = std::max(0, x0 - reach), hi = std::min(w, x1 + reach);
#ifdef HF_X86_AVX2
    // g < 2^14 keeps g^2 + dx^2 (dx <= reach <= g) within 31 bits.
    constexpr int kDirectMax = 1 << 14;
    if (cpu_has_avx2() && reach < kDirectMax) {
      const int b0 = x0 - reach, b1 = x1 + reach + 8, i0 = std::max(0, b0), i1 = std::min(w, b1);
      g2_.assign(size_t(b1 - b0), 1 << 30);
      int32_t* g2 = g2_.data() - b0;  // indexed by column
      int top = 0;
      for (int q = i0; q < i1; ++q) {
        const int g = gr[q];
        top = std::max(top, g);
        g2[q] = g < kDirectMax ? g * g : 1 << 30;
      }
      if (top < kDirectMax) return row_direct_avx2(g2_.data(), reach, x1 - x0, out);
    }
#endif
    // f2_[q] = g(q)^2 + q^2: the parabola's value at 0 plus its root's square.
    for (int q = lo; q < hi; ++q) f2_[q] = int64_t(gr[q]) * gr[q] + int64_t(q) * q;
    // The intersections as fractions num / den (den > 0), compared by cross-multiplying: exact in
    // 64 bits (|num| < 2^33, den < 2^14 for the images here) and several times faster than the
    // division a double intersection takes. z_[0] is -infinity: the loop stops at k = 0.
    int k = 0;
    v_[0] = lo;
    for (int q = lo + 1; q < hi; ++q) {
      Frac s;
      const auto meet = [&](int p) {  // where the parabolas rooted at p and q intersect
        s = {f2_[q] - f2_[p], 2 * int64_t(q - p)};
      };
      meet(v_[k]);
      while (k > 0 && s.num * z_[k].den <= z_[k].num * s.den) meet(v_[--k]);
      ++k;
      v_[k] = q;
      z_[k] = s;
    }
    const int last = k;  // z_[last + 1] is +infinity
    k = 0;
    for (int q = x0; q < x1; ++q) {
      while (k < last && z_[k + 1].num < int64_t(q) * z_[k + 1].den) ++k;
      const int64_t dq = q - v_[k];
      out[q - x0] = static_cast<float>(dq * dq + f2_[v_[k]] - int64_t(v_[k]) * v_[k]);
    }
  }

 private:
  struct Frac {
    int64_t num = 0, den = 1;
  };
  std::vector<int> v_;
  std::vector<Frac> z_;
  std::vector<int64_t> f2_;
  std::vector<int32_t> g2_;  // row_direct_avx2's g^2
};

}  // namespace

// The Euclidean distance transform of `fill` (8UC1, 0 = background; outside the image counts as
// foreground, as in OpenCV) evaluated only at the pixels of `box`, exactly (sqrt of the integer
// squared distance, as cv::distanceTransform's DIST_MASK_PRECISE): the column distances to the
// nearest background pixel on all rows, then the lower envelope of parabolas (Felzenszwalb and
// Huttenlocher) only along the rows of the box. The palm box is a fraction of the contour's
// bounding box (which holds the arm), so most of the whole-image row pass is saved.
cv::Mat box_distance_transform(const cv::Mat& fill, cv::Rect box) {
  cv::Mat g;
  column_distances(fill, g);
  cv::Mat out(box.size(), CV_32F);
  RowEnvelope env(fill.cols);
  std::vector<float> d2(box.width);
  for (int y = box.y; y < box.y + box.height; ++y) {
    env.run(g.ptr<uint16_t>(y), box.x, box.x + box.width, d2.data());
    float* o = out.ptr<float>(y - box.y);
    for (int i = 0; i < box.width; ++i) o[i] = std::sqrt(d2[i]);
  }
  return out;
}

DistancePeak box_distance_peak(const cv::Mat& fill, cv::Rect box, double plateau_px) {
  DistancePeak peak;
  if (box.area() <= 0) return peak;
  cv::Mat g;
  column_distances(fill, g);
  RowEnvelope env(fill.cols);
  const int w = box.width;
  std::vector<float> d2(w);
  // The exact distances of box row r on its columns [span[r].first, span[r].second) (empty = not
  // computed), at dist[r * w + i].
  std::vector<float> dist(size_t(box.height) * w);
  std::vector<std::pair<int, int>> span(box.height, {0, 0});
  float max_v = 0;
  const auto exact = [&](int r, int i0, int i1) {
    env.run(g.ptr<uint16_t>(box.y + r), box.x + i0, box.x + i1, d2.data());
    span[r] = {i0, i1};
    float* o = dist.data() + size_t(r) * w + i0;
    const int n = i1 - i0;
    float m = max_v;
    int i = 0;
#if CV_SIMD128
    cv::v_float32x4 vm = cv::v_setall_f32(m);
    for (; i + 4 <= n; i += 4) {  // sqrtps rounds as sqrtf does: the same values
      const cv::v_float32x4 v = cv::v_sqrt(cv::v_load(d2.data() + i));
      cv::v_store(o + i, v);
      vm = cv::v_max(vm, v);
    }
    m = cv::v_reduce_max(vm);
#endif
    for (; i < n; ++i) {
      o[i] = std::sqrt(d2[i]);
      m = std::max(m, o[i]);
    }
    max_v = m;
  };
  // Every kStride-th row exactly; a row between two such rows a < r < b cannot exceed, at any
  // column, min(d_a + (r - a), d_b + (b - r)) (the distance changes by at most 1 per pixel of
  // displacement), so only the span of columns of row r whose bound reaches the plateau is
  // computed, and only on the rows where there is one. The maximum only grows, and the level
  // with it, so a column left out stays below the final plateau.
  constexpr int kStride = 8;
  std::vector<int> coarse;
  for (int r = 0; r < box.height; r += kStride) coarse.push_back(r);
  if (coarse.back() != box.height - 1) coarse.push_back(box.height - 1);
  for (int r : coarse) exact(r, 0, w);
  constexpr float kSlack = 1e-3f;  // float rounding of the square roots
  for (size_t k = 0; k + 1 < coarse.size(); ++k) {
    const int a = coarse[k], b = coarse[k + 1];
    const float *da = dist.data() + size_t(a) * w, *db = dist.data() + size_t(b) * w;
    for (int r = a + 1; r < b; ++r) {
      const float reach = static_cast<float>(static_cast<double>(max_v) - plateau_px) - kSlack;
      const float ua = static_cast<float>(r - a), ub = static_cast<float>(b - r);
      const auto reaches = [&](int i) { return std::min(da[i] + ua, db[i] + ub) >= reach; };
      int i0 = 0, i1 = w;
      while (i0 < w && !reaches(i0)) ++i0;
      if (i0 == w) continue;
      while (!reaches(i1 - 1)) --i1;
      exact(r, i0, i1);
    }
  }
  peak.max = max_v;
  const float level = static_cast<float>(static_cast<double>(max_v) - plateau_px);
  double sx = 0, sy = 0;
  for (int r = 0; r < box.height; ++r) {
    const float* d = dist.data() + size_t(r) * w;
    int64_t row_x = 0, row_n = 0;
    for (int i = span[r].first; i < span[r].second; ++i) {
      const bool in = d[i] >= level;
      row_x += in ? i : 0;
      row_n += in;
    }
    sx += double(row_x) + double(row_n) * box.x;
    sy += double(row_n) * (box.y + r);
    peak.count += static_cast<int>(row_n);
  }
  if (peak.count > 0) peak.centroid = {sx / peak.count, sy / peak.count};
  return peak;
}

void straight_runs_joined(const std::vector<cv::Point>& poly, std::vector<cv::Point>& out) {
  out.clear();
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const cv::Point& prev = poly[(i + n - 1) % n];
    const cv::Point& next = poly[(i + 1) % n];
    if (next - poly[i] != poly[i] - prev) out.push_back(poly[i]);
  }
  if (out.size() < 3) out = poly;  // degenerate: as it is
}

namespace {

// Distance-transform maximum of the filled contour inside `box` (image coordinates).
// `notches`: shallow convexity defects filled up to their hull chord before the transform.
void palm_centre(const std::vector<cv::Point>& contour, const std::vector<Defect>& notches,
                 cv::Rect box, double plateau_px, HandFeatures2D& f) {
  const cv::Rect bounds = cv::boundingRect(contour);
  const cv::Rect roi(bounds.x - 1, bounds.y - 1, bounds.width + 2, bounds.height + 2);
  cv::Mat fill(roi.size(), CV_8UC1);
  // Each polygon filled on its own (their union; fillPoly's one call would fill by parity).
  // fillPoly is drawContours' filled raster without its conversion of every contour per call.
  std::vector<cv::Point> corners;
  const auto fill_poly = [&](const std::vector<cv::Point>& poly) {
    straight_runs_joined(poly, corners);
    const cv::Point* pts = corners.data();
    const int count = static_cast<int>(corners.size());
    cv::fillPoly(fill, &pts, &count, 1, cv::Scalar(255), cv::LINE_8, 0, -roi.tl());
  };
  // The contour itself (unit steps, from findContours) by fill_unit_polygon: fillPoly's pixels
  // in O(points + rows) on bits, several times faster than fillPoly's edge lists.
  {
    BitImage bits(roi.height, roi.width, 0);
    std::vector<cv::Point> local(contour);
    for (cv::Point& q : local) q -= roi.tl();
    if (fill_unit_polygon(local, bits)) {
      unpack(bits, fill);
    } else {
      fill.setTo(0);
      fill_poly(contour);
    }
  }
  const int n = static_cast<int>(contour.size());
  std::vector<cv::Point> piece;
  for (const Defect& d : notches) {
    piece.clear();  // the contour from the defect's start to its end, closed by the hull chord
    for (int i = d.start;; i = (i + 1) % n) {
      piece.push_back(contour[i]);
      if (i == d.end) break;
    }
    fill_poly(piece);
  }
  cv::Rect search = (box & roi) - roi.tl();
  if (search.area() == 0) search = cv::Rect(0, 0, roi.width, roi.height);
  const DistancePeak peak = box_distance_peak(fill, search, plateau_px);
  // The maximum is a plateau on a flat palm; its centroid is stable between the two views, where
  // the argmax alone jumps by pixels (= millimetres of depth).
  f.palm = cv::Point2f(peak.centroid) + cv::Point2f(roi.tl());
  f.palm_radius = peak.max;
  f.palm_box = box;
}

}  // namespace

namespace {

// The extreme of `pts` along `axis` (from `palm`), refined by a parabola t(s) through the points
// near it (the rounded finger end), plus half a pixel (contour pixels lie inside the silhouette
// edge).
cv::Point2f apex_along(const std::vector<cv::Point2f>& pts, cv::Point2f palm, cv::Point2f axis) {
  const cv::Point2f across(-axis.y, axis.x);
  float t_max = -1e9f;
  for (const auto& q : pts) t_max = std::max(t_max, (q - palm).dot(axis));
  // Least squares t = a2 u^2 + a1 u + a0 by its normal equations (3 x 3): by Cholesky (N is
  // symmetric, positive definite unless the points leave it singular); when it is not, by SVD:
  // the minimum-norm solution, as an SVD of the points' system gives.
  cv::Matx33d N = cv::Matx33d::zeros();
  cv::Vec3d r(0, 0, 0);
  int rows = 0;
  for (const auto& q : pts) {
    const double t = (q - palm).dot(axis), u = (q - palm).dot(across);
    if (t < t_max - kApexBandPx) continue;
    const cv::Vec3d v(u * u, u, 1.0);
    N += v * v.t();
    r += v * t;
    ++rows;
  }
  double s_apex = 0, t_apex = t_max;
  cv::Vec3d x;
  const auto fit = [&] {
    return cv::solve(N, r, x, cv::DECOMP_CHOLESKY) || cv::solve(N, r, x, cv::DECOMP_SVD);
  };
  if (rows >= 4 && fit() && x[0] < 0) {
    const double a2 = x[0], a1 = x[1], a0 = x[2];
    s_apex = -a1 / (2 * a2);
    t_apex = a0 - a1 * a1 / (4 * a2);
  } else {
    double best = -1e9;
    for (const auto& q : pts)
      if ((q - palm).dot(axis) > best) {
        best = (q - palm).dot(axis);
        s_apex = (q - palm).dot(across);
      }
  }
  if (!(std::abs(t_apex - t_max) < kApexBandPx)) t_apex = t_max;  // a flat fit
  t_apex += 0.5;
  return palm + axis * static_cast<float>(t_apex) + across * static_cast<float>(s_apex);
}

constexpr double kDistalMaxTurnDeg = 30;

// The major axis of `pts`, oriented along `towards`: the principal eigenvector of their 2 x 2
// covariance, in closed form (what cv::PCA computes, without its allocations).
cv::Point2f major_axis(const std::vector<cv::Point2f>& pts, cv::Point2f towards) {
  double mx = 0, my = 0;
  for (const auto& q : pts) mx += q.x, my += q.y;
  mx /= static_cast<double>(pts.size()), my /= static_cast<double>(pts.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& q : pts) {
    const double dx = q.x - mx, dy = q.y - my;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
  }
  // The eigenvector's angle: tan(2 theta) = 2 sxy / (sxx - syy).
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);
  const cv::Point2f major(static_cast<float>(std::cos(theta)), static_cast<float>(std::sin(theta)));
  return major.dot(towards) < 0 ? -major : major;
}

}  // namespace

cv::Point2f finger_apex(const std::vector<cv::Point>& contour, int from, int to, cv::Point2f palm,
                        float palm_radius, cv::Point2f initial, bool radial_axis,
                        double distal_ratio) {
  const int n = static_cast<int>(contour.size());
  // The finger's own contour points: those of the segment outside the palm circle.
  std::vector<cv::Point2f> pts;
  const int len = ((to - from) % n + n) % n + 1;
  for (int k = 0; k < len; ++k) {
    const cv::Point2f q(contour[(from + k) % n]);
    if (cv::norm(q - palm) > kApexPalmRatio * palm_radius) pts.push_back(q);
  }
  if (pts.size() < 5) return initial;
  // Finger axis: the major axis of those points (or the palm-to-initial direction), oriented
  // away from the palm.
  cv::Point2f axis = initial - palm;
  if (radial_axis)
    axis *= 1.0f / std::max(1e-6f, static_cast<float>(cv::norm(axis)));
  else
    axis = major_axis(pts, axis);
  cv::Point2f apex = apex_along(pts, palm, axis);
  // The distal axis: the major axis of the points near the apex (a bent finger's end).
  const double reach = distal_ratio * palm_radius;
  for (int it = 0; reach > 0 && it < 2; ++it) {
    std::vector<cv::Point2f> near;
    for (const auto& q : pts)
      if (cv::norm(q - apex) <= reach) near.push_back(q);
    if (near.size() < 5) break;
    const cv::Point2f distal = major_axis(near, axis);
    // Near the end cap alone the points' major axis can run across the finger: keep the axis
    // within kDistalMaxTurnDeg of the finger's.
    if (distal.dot(axis) < std::cos(kDistalMaxTurnDeg * CV_PI / 180)) break;
    axis = distal;
    apex = apex_along(pts, palm, axis);
  }
  return apex;
}

void closed_middle_tip(const std::vector<cv::Point>& contour, cv::Size image,
                       const HandFeaturesParams& p, HandFeatures2D& f) {
  const int n = static_cast<int>(contour.size());
  const auto on_border = [&](cv::Point q) {
    return image.area() > 0 &&
           (q.x <= 1 || q.y <= 1 || q.x >= image.width - 2 || q.y >= image.height - 2);
  };
  // The arm leaves the image where the contour runs along its border; the fingers point away.
  cv::Point2f cut(0, 0);
  int cut_n = 0;
  for (const cv::Point& q : contour)
    if (on_border(q)) {
      cut += cv::Point2f(q);
      ++cut_n;
    }
  const cv::Point2f arm = cut_n ? cut * (1.0f / cut_n) - f.palm : cv::Point2f(0, 0);
  int far = -1;
  double far_d = p.tip_distance_ratio * f.palm_radius;
  for (int i = 0; i < n; ++i) {
    const cv::Point q = contour[i];
    if (on_border(q) || (cv::Point2f(q) - f.palm).dot(arm) > 0) continue;
    const double d = cv::norm(cv::Point2f(q) - f.palm);
    if (d > far_d) {
      far_d = d;
      far = i;
    }
  }
  if (far < 0) return;
  // The finger end around it: the contiguous contour points within half a palm radius.
  const double reach = 0.5 * f.palm_radius;
  const cv::Point2f at(contour[far]);
  int from = far, to = far;
  for (int k = 1; k < n / 2 && cv::norm(cv::Point2f(contour[(far - k + n) % n]) - at) < reach; ++k)
    from = (far - k + n) % n;
  for (int k = 1; k < n / 2 && cv::norm(cv::Point2f(contour[(far + k) % n]) - at) < reach; ++k)
    to = (far + k) % n;
  f.tips.push_back(p.tip == "apex" ? finger_apex(contour, from, to, f.palm, f.palm_radius, at, true,
                                                 p.distal_ratio)
                                   : at);
  f.middle = static_cast<int>(f.tips.size()) - 1;
}

void label_thumb_middle(HandFeatures2D& f) {
  f.thumb = f.middle = -1;
  const int n = static_cast<int>(f.tips.size());
  if (n < 3) return;
  std::vector<double> ang(n);
  for (int i = 0; i < n; ++i) ang[i] = std::atan2(f.tips[i].y - f.palm.y, f.tips[i].x - f.palm.x);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ang[a] < ang[b]; });
  const auto gap = [&](int k) {  // from order[k] to order[k + 1], counter-clockwise, in [0, 2pi)
    const double g = ang[order[(k + 1) % n]] - ang[order[k]];
    return g < 0 ? g + 2 * CV_PI : g;
  };
  int widest = 0;
  for (int k = 1; k < n; ++k)
    if (gap(k) > gap(widest)) widest = k;
  std::vector<int> seq(n);  // tips in angular order, starting after the wrist-side gap
  for (int k = 0; k < n; ++k) seq[k] = order[(widest + 1 + k) % n];
  // seq.front() = order[widest + 1], seq.back() = order[widest]
  const double first_gap = gap((widest + 1) % n), last_gap = gap((widest + n - 1) % n);
  f.thumb = first_gap >= last_gap ? seq.front() : seq.back();
  // Counting from the thumb: index, then middle. The finger lost most often is the little one
  // (its wrist-side defect is shallow), which this order does not depend on.
  f.middle = f.thumb == seq.front() ? seq[2] : seq[n - 3];
}

HandFeatures2D extract_hand_features(const std::vector<cv::Point>& contour,
                                     const HandFeaturesParams& p, cv::Size image,
                                     const std::vector<int>* hull) {
  HandFeatures2D f;
  if (contour.size() < 4) return f;
  const Convexity c = convexity(contour, p.defect_depth_px, hull);
  for (const auto& d : c.deep) f.defects.push_back(contour[d.far]);
  const cv::Rect box = f.defects.size() >= 2 ? cv::boundingRect(f.defects) + cv::Size(1, 1)
                                             : cv::boundingRect(contour);
  std::vector<Defect> notches;
  for (const Defect& d : c.shallow)
    if (d.depth <= p.notch_fill_px) notches.push_back(d);
  palm_centre(contour, notches, box, p.plateau_px, f);
  const int nd = static_cast<int>(c.deep.size());
  for (int k = 0; k < nd; ++k) {
    const int from = c.deep[k].end, to = c.deep[(k + 1) % nd].start;
    std::vector<cv::Point2f> verts;
    bool cut = false;
    for (int h : c.hull) {
      const bool inside = from <= to ? (h >= from && h <= to) : (h >= from || h <= to);
      if (!inside) continue;
      verts.emplace_back(contour[h]);
      const cv::Point q = contour[h];
      if (image.area() > 0 &&
          (q.x <= 1 || q.y <= 1 || q.x >= image.width - 2 || q.y >= image.height - 2))
        cut = true;
    }
    if (verts.empty() || cut) continue;
    cv::Point2f mean(0, 0);
    for (const auto& v : verts) mean += v;
    mean *= 1.0f / static_cast<float>(verts.size());
    double spread = 0;
    for (const auto& v : verts) spread = std::max(spread, cv::norm(v - mean));
    if (spread > p.tip_spread_ratio * f.palm_radius) continue;
    if (cv::norm(mean - f.palm) <= p.tip_distance_ratio * f.palm_radius) continue;
    f.tips.push_back(p.tip == "apex"
                         ? finger_apex(contour, c.deep[k].far, c.deep[(k + 1) % nd].far, f.palm,
                                       f.palm_radius, mean, false, p.distal_ratio)
                         : mean);
  }
  label_thumb_middle(f);
  if (f.middle < 0 && p.closed_middle) closed_middle_tip(contour, image, p, f);
  return f;
}

void HandFeatures::process(ProcessContext& ctx) {
  const HandContour* c = ctx.get<HandContour>("contour");
  if (!c) return;
  ctx.emit("features", extract_hand_features(c->points, p_, c->image_size, &c->hull));
}

HF_REGISTER_NODE(HandFeatures)

}  // namespace hf::nodes
