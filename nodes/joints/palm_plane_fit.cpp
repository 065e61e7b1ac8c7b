// lack_depth_angles' palm plane (fit_palm_plane, nodes/joints/lack_depth_angles.hpp): trimmed
// least squares through the palm disc's depth pixels, restarting from the surface behind fingers
// folded over the palm.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>

#include "nodes/joints/lack_depth_angles.hpp"

namespace hf::lack {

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

}  // namespace hf::lack
