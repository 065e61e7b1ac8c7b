// DBSCAN (Ester et al. 1996) as in Lack 2014, Algorithms 1-3, with the region query answered by a
// uniform grid of eps-sized cells (only the 3x3 cells around a point are searched), so clustering
// n points costs O(n * density) instead of the thesis' O(n^2) scan.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace hf::lack {

inline constexpr int kNoise = -1;

// Cluster labels per point: 0, 1, ... in order of discovery, or kNoise. A point is a core point
// when at least `min_pts` points (itself included) lie within distance `eps`. When given,
// `distance_checks` receives the number of point distances computed (what the grid saves).
std::vector<int> dbscan(const std::vector<cv::Point2f>& pts, double eps, int min_pts,
                        uint64_t* distance_checks = nullptr);

// The same clustering for distinct points of a lattice with `spacing` (every coordinate differs
// from the first point's by a multiple of it), e.g. a mask's pixels: the region query reads the
// lattice offsets within eps from a dense index over the points' box, so no cell lists are built
// and nothing is sorted. Gives dbscan()'s labels on the same points, in the same order (the
// labels do not depend on the order in which a cluster's neighbours are walked). Throws on points
// off the lattice or duplicated.
std::vector<int> dbscan_lattice(const std::vector<cv::Point>& pts, int spacing, double eps,
                                int min_pts);

}  // namespace hf::lack
