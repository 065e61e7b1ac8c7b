#include "nodes/eval/depth_stats.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "nodes/eval/evaluator.hpp"

namespace hf::eval {

std::optional<DepthStats> measure_hand_depth(const cv::Mat& depth_mm, const lack::PalmCircle& palm,
                                             double band_mm) {
  check_mat(depth_mm, CV_16UC1, "depth");
  if (palm.depth_mm <= 0 || palm.radius <= 0) return std::nullopt;
  const int reach = static_cast<int>(std::ceil(4 * palm.radius)) + 16;
  const cv::Rect box = cv::Rect(cvRound(palm.center.x) - reach, cvRound(palm.center.y) - reach,
                                2 * reach + 1, 2 * reach + 1) &
                       cv::Rect(0, 0, depth_mm.cols, depth_mm.rows);
  if (box.empty()) return std::nullopt;
  const cv::Mat d = depth_mm(box);
  cv::Mat near(d.size(), CV_8UC1, cv::Scalar(0));
  const cv::Point2f c = palm.center - cv::Point2f(box.tl());
  const float r4 = 4 * palm.radius;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const uint16_t v = d.at<uint16_t>(y, x);
      const float dx = x - c.x, dy = y - c.y;
      if (v && std::abs(v - palm.depth_mm) < band_mm && dx * dx + dy * dy < r4 * r4)
        near.at<uint8_t>(y, x) = 255;
    }
  // The component holding the palm centre (or the near pixel closest to it).
  cv::Point seed(cvRound(c.x), cvRound(c.y));
  if (!cv::Rect(0, 0, d.cols, d.rows).contains(seed) || !near.at<uint8_t>(seed)) {
    std::vector<cv::Point> nz;
    cv::findNonZero(near, nz);
    if (nz.empty()) return std::nullopt;
    seed = *std::min_element(nz.begin(), nz.end(), [&](cv::Point a, cv::Point b) {
      return cv::norm(cv::Point2f(a) - c) < cv::norm(cv::Point2f(b) - c);
    });
  }
  cv::floodFill(near, seed, cv::Scalar(128), nullptr, cv::Scalar(0), cv::Scalar(0), 8);
  cv::Mat s = near == 128;
  cv::morphologyEx(s, s, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(s.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(s, contours, -1, cv::Scalar(255), cv::FILLED);
  cv::Mat inner, outer, far_in, far_out;
  cv::erode(s, inner, cv::Mat(), cv::Point(-1, -1), 2);
  cv::dilate(s, outer, cv::Mat(), cv::Point(-1, -1), 3);
  cv::dilate(s, far_in, cv::Mat(), cv::Point(-1, -1), 6);
  cv::dilate(s, far_out, cv::Mat(), cv::Point(-1, -1), 12);
  const cv::Mat rim = s & ~inner, ring = outer & ~s, bg_ring = far_out & ~far_in;
  const cv::Mat none = d == 0;
  const int n_rim = cv::countNonZero(rim), n_inner = cv::countNonZero(inner),
            n_ring = cv::countNonZero(ring);
  if (n_rim < 20 || n_inner < 20 || n_ring < 20) return std::nullopt;
  DepthStats st;
  st.rim_holes = static_cast<double>(cv::countNonZero(rim & none)) / n_rim;
  st.inner_holes = static_cast<double>(cv::countNonZero(inner & none)) / n_inner;
  // Background: the readings well behind the palm in the ring 6-12 px out, near each ring pixel
  // (within kLocalPx): a background that is not one plane (a wall and a body, a slanted desk) is
  // judged where it is, so that a reading on it is not taken for a mixed one; the median of the
  // whole ring where none is near.
  std::vector<double> bg;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x)
      if (bg_ring.at<uint8_t>(y, x) && d.at<uint16_t>(y, x) > palm.depth_mm + 30)
        bg.push_back(d.at<uint16_t>(y, x));
  const double z_bg = bg.empty() ? 1e9 : median(bg);
  constexpr int kLocalPx = 6;
  int flying = 0, gap_ring = 0, gap_missing = 0;
  std::vector<double> in, local;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      if (!ring.at<uint8_t>(y, x)) continue;
      local.clear();
      for (int ny = std::max(0, y - kLocalPx); ny <= std::min(d.rows - 1, y + kLocalPx); ++ny)
        for (int nx = std::max(0, x - kLocalPx); nx <= std::min(d.cols - 1, x + kLocalPx); ++nx)
          if (bg_ring.at<uint8_t>(ny, nx) && d.at<uint16_t>(ny, nx) > palm.depth_mm + 30)
            local.push_back(d.at<uint16_t>(ny, nx));
      const uint16_t v = d.at<uint16_t>(y, x);
      if (!local.empty()) ++gap_ring, gap_missing += !v;
      const double z_far = local.empty() ? z_bg : median(local);
      if (!v || v >= z_far - 30) continue;
      // The hand's reading next to it (the median of the silhouette's readings within 3 px): a
      // reading that continues the surface there (the forearm going on) is not a mixed one.
      in.clear();
      for (int ny = std::max(0, y - 3); ny <= std::min(d.rows - 1, y + 3); ++ny)
        for (int nx = std::max(0, x - 3); nx <= std::min(d.cols - 1, x + 3); ++nx)
          if (s.at<uint8_t>(ny, nx) && d.at<uint16_t>(ny, nx)) in.push_back(d.at<uint16_t>(ny, nx));
      flying += !in.empty() && v > median(in) + 30;
    }
  st.edge_gap = gap_ring ? static_cast<double>(gap_missing) / gap_ring : 0;
  st.flying = static_cast<double>(flying) / n_ring;
  // The palm disc: plane fit and the steps between distinct readings.
  std::vector<cv::Vec3d> pts;
  const float rp = 0.5f * palm.radius;
  for (int y = std::max(0, cvFloor(c.y - rp)); y <= std::min(d.rows - 1, cvCeil(c.y + rp)); ++y)
    for (int x = std::max(0, cvFloor(c.x - rp)); x <= std::min(d.cols - 1, cvCeil(c.x + rp)); ++x) {
      const float dx = x - c.x, dy = y - c.y;
      const uint16_t v = d.at<uint16_t>(y, x);
      if (v && s.at<uint8_t>(y, x) && dx * dx + dy * dy <= rp * rp)
        pts.push_back({dx, dy, double(v)});
    }
  if (pts.size() < 10) return std::nullopt;
  cv::Mat A(static_cast<int>(pts.size()), 3, CV_64F), b(static_cast<int>(pts.size()), 1, CV_64F);
  for (size_t i = 0; i < pts.size(); ++i) {
    A.at<double>(static_cast<int>(i), 0) = pts[i][0];
    A.at<double>(static_cast<int>(i), 1) = pts[i][1];
    A.at<double>(static_cast<int>(i), 2) = 1;
    b.at<double>(static_cast<int>(i)) = pts[i][2];
  }
  cv::Mat plane;
  cv::solve(A, b, plane, cv::DECOMP_SVD);
  const cv::Mat res = A * plane - b;
  st.palm_noise_mm = std::sqrt(res.dot(res) / static_cast<double>(pts.size()));
  std::vector<double> vals;
  for (const auto& p : pts) vals.push_back(p[2]);
  std::sort(vals.begin(), vals.end());
  vals.erase(std::unique(vals.begin(), vals.end()), vals.end());
  st.step_mm = vals.size() > 1 ? (vals.back() - vals.front()) / (vals.size() - 1) : 0;
  return st;
}

DepthStats median_stats(const std::vector<DepthStats>& frames) {
  const auto med = [&](double DepthStats::*m) {
    std::vector<double> v;
    for (const auto& f : frames) v.push_back(f.*m);
    return median(v);
  };
  DepthStats out;
  out.rim_holes = med(&DepthStats::rim_holes);
  out.inner_holes = med(&DepthStats::inner_holes);
  out.palm_noise_mm = med(&DepthStats::palm_noise_mm);
  out.flying = med(&DepthStats::flying);
  out.step_mm = med(&DepthStats::step_mm);
  out.edge_gap = med(&DepthStats::edge_gap);
  return out;
}

}  // namespace hf::eval
