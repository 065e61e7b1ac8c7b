// lack_overlay: the 2D view of Lack 2014 Fig. 1.2(b) / Fig. 3.17: the camera image (or the depth
// map, colour-mapped) with the finger clusters tinted, the palm circle and centre, the base joints
// and the numbered fingertips; with `model` connected (the hand_model_render image of the
// estimated angles, the thesis' 3D simulation) the two are placed side by side.
//
// Inputs: image (Mat 8UC3, or 16UC1 depth in mm), fingers (NumberedFingers, optional), clusters
//   (FingerClusters, optional), model (Mat 8UC3, optional)
// Outputs: image (Mat 8UC3)
// Parameters: depth_max_mm (for colour-mapping a depth input)
//
//   - id: overlay
//     type: lack_overlay
//     inputs: { image: camera.color, fingers: kalman.fingers, clusters: clusters.clusters,
//               model: simulation.image }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct OverlayParams {
  double depth_max_mm = 1500;
};

class Overlay final : public Node {
 public:
  using Params = OverlayParams;
  static NodeSpec spec();
  explicit Overlay(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::lack
