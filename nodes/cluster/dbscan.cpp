#include "nodes/cluster/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hf::lack {
namespace {

// Points sorted into a dense array of eps-sized cells over their bounding box (counting sort),
// so a query reads the 3x3 cells around a point without hashing.
class Grid {
 public:
  Grid(const std::vector<cv::Point2f>& pts, double eps) : pts_(pts), eps_(eps) {
    float x0 = pts[0].x, y0 = pts[0].y, x1 = x0, y1 = y0;
    for (const auto& p : pts) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
    origin_ = {x0, y0};
    cols_ = static_cast<int>((x1 - x0) / eps_) + 1;
    rows_ = static_cast<int>((y1 - y0) / eps_) + 1;
    start_.assign(static_cast<size_t>(cols_) * rows_ + 1, 0);
    cell_of_.resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      cell_of_[i] = index(cell(pts[i]));
      ++start_[cell_of_[i] + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(pts.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < pts.size(); ++i) order_[fill[cell_of_[i]]++] = static_cast<int>(i);
  }
  // Algorithm 3: every point within eps of point i (i itself included). Adds the number of
  // distances it computed to `checks` when given.
  void query(int i, std::vector<int>& out, uint64_t* checks) const {
    out.clear();
    const cv::Point c = cell(pts_[i]);
    const float e2 = static_cast<float>(eps_ * eps_);
    for (int cy = std::max(0, c.y - 1); cy <= std::min(rows_ - 1, c.y + 1); ++cy)
      for (int cx = std::max(0, c.x - 1); cx <= std::min(cols_ - 1, c.x + 1); ++cx) {
        const int k = cy * cols_ + cx;
        if (checks) *checks += start_[k + 1] - start_[k];
        for (int n = start_[k]; n < start_[k + 1]; ++n) {
          const int j = order_[n];
          const cv::Point2f d = pts_[j] - pts_[i];
          if (d.x * d.x + d.y * d.y <= e2) out.push_back(j);
        }
      }
    // In input order, as a scan over the data set returns them.
    std::sort(out.begin(), out.end());
  }

 private:
  cv::Point cell(cv::Point2f p) const {
    return {static_cast<int>((p.x - origin_.x) / eps_), static_cast<int>((p.y - origin_.y) / eps_)};
  }
  int index(cv::Point c) const { return c.y * cols_ + c.x; }
  const std::vector<cv::Point2f>& pts_;
  double eps_;
  cv::Point2f origin_;
  int cols_ = 0, rows_ = 0;
  std::vector<int> start_, order_, cell_of_;
};

}  // namespace

std::vector<int> dbscan(const std::vector<cv::Point2f>& pts, double eps, int min_pts,
                        uint64_t* distance_checks) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> label(n, kNoise);
  if (n == 0 || eps <= 0) return label;
  std::vector<char> visited(n, 0);
  const Grid grid(pts, eps);
  std::vector<int> nb, nb2;
  int cluster = 0;
  for (int p = 0; p < n; ++p) {  // Algorithm 1
    if (visited[p]) continue;
    visited[p] = 1;
    grid.query(p, nb, distance_checks);
    if (static_cast<int>(nb.size()) < min_pts) continue;  // noise (may become a border point)
    const int c = cluster++;
    label[p] = c;
    // Algorithm 2: the neighbour list grows while it is walked.
    std::vector<int> seeds = nb;
    for (size_t k = 0; k < seeds.size(); ++k) {
      const int q = seeds[k];
      if (!visited[q]) {
        visited[q] = 1;
        grid.query(q, nb2, distance_checks);
        if (static_cast<int>(nb2.size()) >= min_pts)
          seeds.insert(seeds.end(), nb2.begin(), nb2.end());
      }
      if (label[q] == kNoise) label[q] = c;
    }
  }
  return label;
}

std::vector<int> dbscan_lattice(const std::vector<cv::Point>& pts, int spacing, double eps,
                                int min_pts) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> label(n, kNoise);
  if (n == 0 || eps <= 0) return label;
  if (spacing < 1) throw std::invalid_argument("dbscan_lattice: spacing must be >= 1");
  cv::Point lo = pts[0], hi = pts[0];
  for (const cv::Point& p : pts) {
    lo.x = std::min(lo.x, p.x), lo.y = std::min(lo.y, p.y);
    hi.x = std::max(hi.x, p.x), hi.y = std::max(hi.y, p.y);
  }
  const auto floor_div = [](int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  // lattice coordinates relative to the box, on the lattice through pts[0]
  const int ox = pts[0].x - spacing * floor_div(pts[0].x - lo.x, spacing);
  const int oy = pts[0].y - spacing * floor_div(pts[0].y - lo.y, spacing);
  // The offsets within eps, with the same float test as the grid query of dbscan().
  const float e2 = static_cast<float>(eps * eps);
  const int reach = static_cast<int>(eps / spacing) + 1;
  // The index is padded by `reach` cells on every side, so a neighbour lookup needs no bounds
  // check: an offset is one add to the point's cell.
  const int cols = (hi.x - ox) / spacing + 1 + 2 * reach;
  const int rows = (hi.y - oy) / spacing + 1 + 2 * reach;
  std::vector<int> offsets;
  for (int j = -reach; j <= reach; ++j)
    for (int i = -reach; i <= reach; ++i) {
      const float fx = static_cast<float>(i * spacing), fy = static_cast<float>(j * spacing);
      if (fx * fx + fy * fy <= e2) offsets.push_back(j * cols + i);
    }
  // Reused per thread: a frame's box of finger pixels is ~100 KiB of indices.
  thread_local std::vector<int> index;
  index.assign(static_cast<size_t>(cols) * rows, -1);
  std::vector<int> cell(n);
  for (int i = 0; i < n; ++i) {
    const int dx = pts[i].x - ox, dy = pts[i].y - oy;
    if (dx % spacing || dy % spacing)
      throw std::invalid_argument("dbscan_lattice: point " + std::to_string(i) +
                                  " is off the lattice of spacing " + std::to_string(spacing));
    cell[i] = (dy / spacing + reach) * cols + dx / spacing + reach;
    if (index[cell[i]] >= 0)
      throw std::invalid_argument("dbscan_lattice: point " + std::to_string(i) + " is a duplicate");
    index[cell[i]] = i;
  }
  // The region query (Algorithm 3) into `nb`; returns whether the point is a core point.
  std::vector<int> nb;
  nb.reserve(offsets.size());
  const auto query = [&](int p) {
    nb.clear();
    const int* at = index.data() + cell[p];
    for (const int o : offsets)
      if (const int k = at[o]; k >= 0) nb.push_back(k);
    return static_cast<int>(nb.size()) >= min_pts;
  };
  std::vector<char> visited(n, 0);
  std::vector<int> queue;
  int cluster = 0;
  for (int p = 0; p < n; ++p) {  // Algorithm 1
    if (visited[p]) continue;
    visited[p] = 1;
    if (!query(p)) continue;
    const int c = cluster++;
    // Algorithm 2 with each point queued once: a neighbour of a core point joins the cluster
    // unless an earlier cluster has it, and is queried once.
    const auto expand = [&] {
      for (const int k : nb) {
        if (label[k] == kNoise) label[k] = c;
        if (!visited[k]) visited[k] = 1, queue.push_back(k);
      }
    };
    label[p] = c;
    queue.clear();
    expand();
    for (size_t k = 0; k < queue.size(); ++k)
      if (query(queue[k])) expand();
  }
  return label;
}

}  // namespace hf::lack
