// points_filter: temporal smoothing of the stereo AR system's three 3D points (palm centre, middle
// fingertip, thumb tip; Ng, Tan, Wong, 000_..., Sec. III-D) before the pose, so the cube does not
// jitter with the per-frame segmentation noise. Each point has its own One-Euro filter
// (nodes/filter/one_euro.hpp; beta per mm/s); disparities pass through unfiltered. Not in the
// paper (which draws each frame's pose as measured): graphs/ng2014_stereo_ar.yaml puts it
// between stereo_triangulate and hand_pose; `--set smooth.bypass=true` gives the paper's chain.
// A frame without points emits nothing; a gap longer than max_gap_s restarts the filters, and so
// does a frame with a non-finite point (passed on unfiltered).
//
// Inputs: points (HandFeatures3D)   Outputs: points (HandFeatures3D, smoothed)
// Parameters: min_cutoff (Hz), beta (1/mm), d_cutoff (Hz), max_gap_s, bypass
//
//   - id: smooth
//     type: points_filter
//     inputs: { points: points.points }
//     params: { min_cutoff: 1.0, beta: 0.05 }
#pragma once

#include <opencv2/core.hpp>

#include "core/node.hpp"
#include "nodes/filter/one_euro.hpp"

namespace hf::nodes {

struct PointsFilterParams {
  double min_cutoff = 1.0, beta = 0.05, d_cutoff = 1.0;
  double max_gap_s = 0.2;
  bool bypass = false;
};

class PointsFilter final : public Node {
 public:
  using Params = PointsFilterParams;
  static NodeSpec spec();
  explicit PointsFilter(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override;

 private:
  Params p_;
  OneEuro<cv::Point3d> palm_, middle_, thumb_;
};

}  // namespace hf::nodes
