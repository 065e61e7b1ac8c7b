// lack_finger_clusters: finger pixels grouped into fingers (Lack 2014, Sec. 3.4.2, Fig. 3.11):
// the palm disc (radius x `cut_factor`) is cut out of the hand mask, the remaining pixels are
// clustered with DBSCAN (Algorithms 1-3, the region query as offsets on the pixel lattice:
// dbscan_lattice in nodes/cluster/dbscan.hpp, same labels as the grid-indexed dbscan()) and each
// fingertip is assigned to the cluster it lies on. Clusters without a tip (the wrist, palm
// corners, noise) and small clusters are dropped; a cluster holding several tips (fingers pressed
// together) is split among them by the angle of its pixels around the palm centre
// (`split_merged`; otherwise it keeps the tip furthest from the palm).
//
// Inputs: segment (HandSegment), palm (PalmCircle), tips (FingertipSet)
// Outputs: clusters (FingerClusters, in tip order)
// Parameters: eps (px), min_pts, stride (cluster every stride-th pixel in x and y), cut_factor,
//   min_pixels, tip_max_px (how far a tip may be from its cluster), split_merged
//
//   - id: clusters
//     type: lack_finger_clusters
//     inputs: { segment: morph.segment, palm: palm.palm, tips: tips.tips }
//     params: { eps: 2.5, min_pts: 4 }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct FingerClustersParams {
  double eps = 2.5;
  int min_pts = 4;
  int stride = 1;
  double cut_factor = 1.15;
  int min_pixels = 15;
  double tip_max_px = 6;
  bool split_merged = true;
};

class FingerClustering final : public Node {
 public:
  using Params = FingerClustersParams;
  static NodeSpec spec();
  explicit FingerClustering(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::lack
