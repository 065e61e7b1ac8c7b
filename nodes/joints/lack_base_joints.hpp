// lack_base_joints: the base joint of each finger (Lack 2014, Sec. 3.4.3, Figs. 3.16-3.17): PCA
// of each cluster's pixels gives its centroid Cf and first principal axis e (the fitted line);
// Algorithm 4 walks from the centroid along the axis towards the palm in `step_px` steps, at most
// `max_steps` (thesis: 40), and the first position within the palm radius is the base joint. When
// the walk never reaches the circle (a finger pointing past the palm), the joint is the point of
// the circle facing the centroid, so every finger has one. The cluster's convex outline goes along
// for the polygon test of the numbering (Alg. 6).
//
// Inputs: clusters (FingerClusters), palm (PalmCircle)
// Outputs: joints (BaseJoints, one per cluster, in the clusters' order)
// Parameters: step_px, max_steps
//
//   - id: joints
//     type: lack_base_joints
//     inputs: { clusters: clusters.clusters, palm: palm.palm }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct BaseJointsParams {
  double step_px = 1;
  int max_steps = 40;
};

class BaseJointsNode final : public Node {
 public:
  using Params = BaseJointsParams;
  static NodeSpec spec();
  explicit BaseJointsNode(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// PCA and Algorithm 4 for one cluster (for tests).
FingerObservation base_joint(const FingerCluster& c, const PalmCircle& palm,
                             const BaseJointsParams& p);

}  // namespace hf::lack
