#include "nodes/screen/display_edges.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hf::screen {

double QuadEvidence::weakest_side() const {
  return *std::min_element(side.begin(), side.end());
}
double QuadEvidence::weakest_corner() const {
  return *std::min_element(corner.begin(), corner.end());
}

cv::Point2d unit(cv::Point2d v) {
  const double n = std::hypot(v.x, v.y);
  return n > 0 ? v / n : cv::Point2d(0, 0);
}

bool cross_lines(cv::Point2d p1, cv::Point2d d1, cv::Point2d p2, cv::Point2d d2, cv::Point2d& out) {
  const double det = d1.x * (-d2.y) - d1.y * (-d2.x);
  if (std::abs(det) < 1e-6) return false;
  const cv::Point2d r = p2 - p1;
  const double t = (r.x * (-d2.y) - r.y * (-d2.x)) / det;
  out = p1 + t * d1;
  return true;
}

namespace {

// The inward normal of side a->b of a clockwise (image y down) quadrilateral.
cv::Point2d inward(cv::Point2d d) {
  return {-d.y, d.x};
}

// The lit edge in a profile p over offsets o0, o0 + h, ... (inwards): from the darkest sample
// (the bezel), the first rise of `step`; the offset where the profile crosses half-way between
// the bezel and the top of that rise. False when the profile never rises by `step`.
bool lit_edge(const double* p, int n, double o0, double h, double step, double& offset) {
  const int m = static_cast<int>(std::min_element(p, p + n) - p);
  const double b = p[m];
  int k = m;
  while (k < n - 1 && p[k] - b < step) ++k;
  if (p[k] - b < step) return false;
  const int reach = std::min(n - 1, k + static_cast<int>(3 / h));
  const double hi = *std::max_element(p + k, p + reach + 1);
  const double half = (b + hi) / 2;
  int j = m;
  while (j < n - 1 && p[j + 1] < half) ++j;
  if (j >= n - 1) return false;
  offset = o0 + h * (j + (half - p[j]) / std::max(1e-6, p[j + 1] - p[j]));
  return true;
}

}  // namespace

DisplayEdges::DisplayEdges(const cv::Mat& grey, const DisplayEdgeParams& p) : grey_(grey), p_(p) {
  CV_Assert(grey.type() == CV_8UC1 && !grey.empty());
  int hist[256] = {};
  for (int r = 0; r < grey.rows; r += 2) {
    const uchar* row = grey.ptr<uchar>(r);
    for (int c = 0; c < grey.cols; c += 2) ++hist[row[c]];
  }
  int total = 0;
  for (int v : hist) total += v;
  auto percentile = [&](double f) {
    int acc = 0;
    for (int v = 0; v < 256; ++v)
      if ((acc += hist[v]) >= f * total) return v;
    return 255;
  };
  const int p5 = percentile(0.05), p50 = percentile(0.5);
  dark_level_ = p5 + p_.dark_frac * (p50 - p5) + 4;
}

double DisplayEdges::sample(double x, double y) const {
  if (x >= 0 && y >= 0 && x < grey_.cols - 1 && y < grey_.rows - 1) return sample_inside(x, y);
  return sample_inside(std::clamp(x, 0.0, grey_.cols - 1.001),
                       std::clamp(y, 0.0, grey_.rows - 1.001));
}

double DisplayEdges::support(cv::Point2d a, cv::Point2d b, double bow, double t0, double t1,
                             int n) const {
  const cv::Point2d d = unit(b - a), nn = inward(d);
  int ok = 0;
  for (int i = 0; i < n; ++i) {
    const double t = n == 1 ? t0 : t0 + (t1 - t0) * i / (n - 1);
    const cv::Point2d c = a + t * (b - a) + 4 * t * (1 - t) * bow * nn;
    double p[15];  // offsets -9 .. +5
    for (int o = -9; o <= 5; ++o) p[o + 9] = sample(c.x + o * nn.x, c.y + o * nn.y);
    auto at = [&](int o) { return p[o + 9]; };
    double bezel = 1e9, outline = -1e9, lit = 0;
    for (int o = -4; o <= 0; ++o) bezel = std::min(bezel, at(o));
    for (int o = -9; o <= -6; ++o) outline = std::max(outline, at(o));
    for (int o = 2; o <= 5; ++o) lit += at(o) / 4;
    // A lit step must sit on the side: the steepest rise within 5 px lies within 3 px of it
    // (texture crossed by a wrong line rises anywhere).
    int rise = 0;
    for (int o = -5; o <= 4; ++o)
      if (at(o + 1) - at(o - 1) > at(rise + 1) - at(rise - 1)) rise = o;
    const bool step = (lit - bezel >= p_.step && std::abs(rise) <= 3) ||
                      outline - bezel >= p_.outline_factor * p_.step;
    ok += step && bezel <= dark_level_;
  }
  return static_cast<double>(ok) / n;
}

bool DisplayEdges::edge_offset(cv::Point2d a, cv::Point2d b, double t0, double t1, double inward_px,
                               double& offset, int samples) const {
  constexpr int kMaxSamples = 16;
  const int kSamples = std::clamp(samples, 3, kMaxSamples);
  constexpr double kStep = 1.0;
  const cv::Point2d nn = inward(unit(b - a));
  const double o0 = -p_.search_out_px;
  const int n_off = static_cast<int>((inward_px - o0) / kStep) + 1;
  double prof[256];
  if (n_off < 4 || n_off > 256) return false;
  // The sample grid: kSamples positions along the side times n_off offsets across it. When it
  // lies inside the image (nearly always) the samples skip the border clamps.
  const cv::Point2d c0 = a + t0 * (b - a) + o0 * nn;
  const cv::Point2d along = (t1 - t0) * (b - a) / (kSamples - 1), across = kStep * nn;
  const cv::Point2d c1 = c0 + (kSamples - 1) * along, c2 = c0 + (n_off - 1) * across;
  const cv::Point2d c3 = c1 + (n_off - 1) * across;
  const double lo_x = std::min({c0.x, c1.x, c2.x, c3.x}), hi_x = std::max({c0.x, c1.x, c2.x, c3.x});
  const double lo_y = std::min({c0.y, c1.y, c2.y, c3.y}), hi_y = std::max({c0.y, c1.y, c2.y, c3.y});
  const bool inside = lo_x >= 0 && lo_y >= 0 && hi_x < grey_.cols - 1 && hi_y < grey_.rows - 1;
  float column[kMaxSamples];
  for (int j = 0; j < n_off; ++j) {
    for (int i = 0; i < kSamples; ++i) {
      const cv::Point2d c = c0 + i * along + j * across;
      column[i] = static_cast<float>(inside ? sample_inside(c.x, c.y) : sample(c.x, c.y));
    }
    std::nth_element(column, column + kSamples / 2, column + kSamples);
    prof[j] = column[kSamples / 2];
  }
  return lit_edge(prof, n_off, o0, kStep, p_.step, offset);
}

bool DisplayEdges::refine(const Quad& q, RefinedQuad& out, int may_miss) const {
  // For side k (q[k] -> q[k+1]): a point on the lit edge near its start (end 0) and near its
  // end (end 1), and the side's direction.
  cv::Point2d pt[4][2], dir[4];
  double off[4][2];
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a(q[k]), b(q[(k + 1) % 4]);
    dir[k] = unit(b - a);
    const double other = cv::norm(cv::Point2d(q[(k + 2) % 4]) - b);
    const double reach = p_.search_in_frac * other + 3;
    for (int end = 0; end < 2; ++end) {
      const double t0 = end == 0 ? 0.06 : 1 - p_.corner_frac;
      const double t1 = end == 0 ? p_.corner_frac : 0.94;
      if (!edge_offset(a, b, t0, t1, reach, off[k][end])) {
        if (may_miss-- <= 0) return false;
        off[k][end] = 0;  // keep q's own line there (something in front of the edge)
      }
      pt[k][end] = a + 0.5 * (t0 + t1) * (b - a) + off[k][end] * inward(dir[k]);
    }
  }
  for (int k = 0; k < 4; ++k) {
    const int prev = (k + 3) % 4;  // corner k joins the end of side k-1 and the start of side k
    cv::Point2d c;
    if (!cross_lines(pt[prev][1], dir[prev], pt[k][0], dir[k], c)) return false;
    out.corners[k] = cv::Point2f(static_cast<float>(c.x), static_cast<float>(c.y));
  }
  // The bow: the middle's offset beyond the chord between the refined corners.
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a(out.corners[k]), b(out.corners[(k + 1) % 4]);
    double mid = 0;
    const double limit = 0.02 * cv::norm(b - a) + 2;
    out.bow[k] = edge_offset(a, b, 0.4, 0.6, limit + 3, mid) && std::abs(mid) <= limit ? mid : 0;
  }
  return true;
}

bool DisplayEdges::refine_sides(const Quad& q, RefinedQuad& out, int may_miss) const {
  // Per side k (q[k] -> q[k+1]): the lit edge's offset at the middle of each of kStretches
  // stretches, then the offset curve c0 + c1 (t - 1/2) + c2 4t(1-t) that most of them agree with
  // (within kTol px), from every triple of them; the chord c0 + c1 (t - 1/2) gives the corners,
  // c2 the bow.
  constexpr int kStretches = 8;
  const double kTol = p_.fit_tol_px;
  cv::Point2d dir[4];
  double c0[4], c1[4];
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a(q[k]), b(q[(k + 1) % 4]);
    dir[k] = unit(b - a);
    const double other = cv::norm(cv::Point2d(q[(k + 2) % 4]) - b);
    const double reach = p_.search_in_frac * other + 3;
    double t[kStretches], o[kStretches];
    int n = 0;
    for (int i = 0; i < kStretches; ++i) {
      // Half the stretches must show the edge: stop when too few are left (a fast no).
      if (n + kStretches - i < kStretches / 2 && may_miss <= 0) return false;
      const double t0 = 0.04 + 0.92 * i / kStretches, t1 = 0.04 + 0.92 * (i + 1) / kStretches;
      if (edge_offset(a, b, t0, t1, reach, o[n], 8)) t[n++] = 0.5 * (t0 + t1);
    }
    const double bow_limit = 0.02 * cv::norm(b - a) + 2;
    int best_in = 0;
    double best_err = 1e9, f0 = 0, f1 = 0, f2 = 0;
    // The curve through three stretches (i < j < l), its bow within bow_limit.
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        for (int l = j + 1; l < n; ++l) {
          const cv::Matx33d A(1, t[i] - 0.5, 4 * t[i] * (1 - t[i]), 1, t[j] - 0.5,
                              4 * t[j] * (1 - t[j]), 1, t[l] - 0.5, 4 * t[l] * (1 - t[l]));
          cv::Vec3d x;
          if (!cv::solve(A, cv::Vec3d(o[i], o[j], o[l]), x, cv::DECOMP_LU)) continue;
          if (std::abs(x[2]) > bow_limit) continue;
          int in = 0;
          double err = 0;
          for (int m = 0; m < n; ++m) {
            const double r = o[m] - (x[0] + x[1] * (t[m] - 0.5) + x[2] * 4 * t[m] * (1 - t[m]));
            if (std::abs(r) <= kTol) ++in, err += std::abs(r);
          }
          if (in > best_in || (in == best_in && err < best_err))
            best_in = in, best_err = err, f0 = x[0], f1 = x[1], f2 = x[2];
        }
    // Half the stretches on one edge, some of them in each half of the side.
    int lo = 0, hi = 0;
    for (int m = 0; m < n; ++m) {
      const double r = o[m] - (f0 + f1 * (t[m] - 0.5) + f2 * 4 * t[m] * (1 - t[m]));
      if (std::abs(r) <= kTol) (t[m] < 0.5 ? lo : hi)++;
    }
    if (best_in < kStretches / 2 || lo == 0 || hi == 0) {
      if (may_miss-- <= 0) return false;
      f0 = f1 = f2 = 0;  // keep q's own side (something in front of the edge)
    }
    c0[k] = f0, c1[k] = f1, out.bow[k] = f2;
  }
  // Side k's chord: base + t (b - a) + (c0 + c1 (t - 1/2)) n, a line through two of its points.
  for (int k = 0; k < 4; ++k) {
    const int prev = (k + 3) % 4;  // corner k joins the end of side k-1 and the start of side k
    auto chord = [&](int s, double t) {
      const cv::Point2d a(q[s]), b(q[(s + 1) % 4]);
      return a + t * (b - a) + (c0[s] + c1[s] * (t - 0.5)) * inward(dir[s]);
    };
    const cv::Point2d p0 = chord(prev, 0), p1 = chord(prev, 1), r0 = chord(k, 0), r1 = chord(k, 1);
    cv::Point2d c;
    if (!cross_lines(p0, unit(p1 - p0), r0, unit(r1 - r0), c)) return false;
    out.corners[k] = cv::Point2f(static_cast<float>(c.x), static_cast<float>(c.y));
  }
  return true;
}

bool DisplayEdges::dark_beside(cv::Point2d p, cv::Point2d d) const {
  const cv::Point2d nn = inward(unit(d));
  for (int o = 1; o <= 5; ++o)
    if (sample(p.x + o * nn.x, p.y + o * nn.y) <= dark_level_ ||
        sample(p.x - o * nn.x, p.y - o * nn.y) <= dark_level_)
      return true;
  return false;
}

bool DisplayEdges::worth_refining(const Quad& q, double min_fraction) const {
  constexpr int kPositions = 10, kReach = 6;
  double p[2 * kReach + 7];
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a(q[k]), b(q[(k + 1) % 4]);
    const cv::Point2d d = unit(b - a), nn = inward(d);
    int ok = 0;
    for (int i = 0; i < kPositions; ++i) {
      const cv::Point2d c = a + (0.1 + 0.8 * i / (kPositions - 1)) * (b - a);
      for (int o = -kReach; o <= kReach + 6; ++o)
        p[o + kReach] = sample(c.x + o * nn.x, c.y + o * nn.y);
      bool hit = false;
      for (int o = 0; o <= 2 * kReach && !hit; ++o) {
        if (p[o] > dark_level_) continue;
        for (int r = o + 2; r <= o + 6 && !hit; ++r) hit = p[r] - p[o] >= p_.step;
      }
      ok += hit;
    }
    if (ok < min_fraction * kPositions) return false;
  }
  return true;
}

QuadEvidence DisplayEdges::evidence(const RefinedQuad& r) const {
  const Quad& q = r.corners;
  QuadEvidence e;
  std::array<double, 4> start{}, end{};
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a(q[k]), b(q[(k + 1) % 4]);
    e.side[k] = support(a, b, r.bow[k], 0.03, 0.97, 40);
    start[k] = support(a, b, r.bow[k], 0.01, 0.09, 8);
    end[k] = support(a, b, r.bow[k], 0.91, 0.99, 8);
  }
  // The bezel's level: the darkest of the samples 2, 3 and 4 px outside every side (a bezel may
  // be 2 px wide, with the lid beyond it; 1 px out is blurred with the picture's edge), at 16
  // places per side.
  std::vector<double> ring;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a(q[k]), b(q[(k + 1) % 4]);
    const cv::Point2d nn = inward(unit(b - a));
    constexpr int kProbes = 16;
    for (int i = 0; i < kProbes; ++i) {
      const double t = 0.05 + 0.9 * i / (kProbes - 1);
      const cv::Point2d c = a + t * (b - a) + 4 * t * (1 - t) * r.bow[k] * nn;
      ring.push_back(
          std::min({sample(c.x - 2 * nn.x, c.y - 2 * nn.y), sample(c.x - 3 * nn.x, c.y - 3 * nn.y),
                    sample(c.x - 4 * nn.x, c.y - 4 * nn.y)}));
    }
  }
  // Corner k is the start of side k and the end of side k-1: both sides must reach it.
  for (int k = 0; k < 4; ++k) e.corner[k] = std::min(start[k], end[(k + 3) % 4]);
  // The picture area's spread: a grid of samples over the quadrilateral shrunk by 10 %.
  cv::Point2d centre(0, 0);
  for (const auto& c : q) centre += cv::Point2d(c) / 4;
  double sum = 0, sum2 = 0;
  int n = 0;
  std::vector<double> inside;
  constexpr int kGrid = 16;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const double u = (i + 0.5) / kGrid, v = (j + 0.5) / kGrid;
      const cv::Point2d top = cv::Point2d(q[0]) * (1 - u) + cv::Point2d(q[1]) * u;
      const cv::Point2d bottom = cv::Point2d(q[3]) * (1 - u) + cv::Point2d(q[2]) * u;
      const cv::Point2d p = centre + 0.9 * (top * (1 - v) + bottom * v - centre);
      const double g = sample(p.x, p.y);
      sum += g, sum2 += g * g, ++n;
      inside.push_back(g);
    }
  const double mean = sum / n;
  e.interior_std = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  auto quantile = [](std::vector<double>& v, double f) {
    const auto at = v.begin() + static_cast<std::ptrdiff_t>(f * (v.size() - 1));
    std::nth_element(v.begin(), at, v.end());
    return *at;
  };
  e.lit_contrast = quantile(inside, 0.75) - quantile(ring, 0.5);
  return e;
}

}  // namespace hf::screen
