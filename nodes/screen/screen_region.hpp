// screen_region: the region of interest the fingertip is kept in (002_..., Sec. II-D "a stable
// and consistent definition of the region of interest"; public code: an exponential moving
// average with weight 0.25 on the new corners). A serial node with state:
//   - a new quadrilateral updates the smoothed corners c <- (1 - alpha) c + alpha q; one whose
//     corners jump more than jump_frac x the region's width is a different screen (or a wrong
//     detection): it is adopted only after it has been seen on confirm_frames frames in a row;
//   - frames without a quadrilateral keep the last region for hold_frames frames, then the
//     region is empty (no screen, no region, rather than a stale one).
//
// Inputs: quad (ScreenQuad)   Outputs: region (ScreenQuad, smoothed)
// Parameters: alpha, jump_frac, confirm_frames, hold_frames
//
//   - id: roi
//     type: screen_region
//     inputs: { quad: refined.quad }
//     params: { alpha: 0.25, hold_frames: 15 }
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "core/node.hpp"

namespace hf::nodes {

struct ScreenRegionParams {
  double alpha = 0.25;
  double jump_frac = 0.1;
  int confirm_frames = 3;
  int hold_frames = 15;
};

class ScreenRegion final : public Node {
 public:
  using Params = ScreenRegionParams;
  static NodeSpec spec();
  explicit ScreenRegion(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override;

 private:
  Params p_;
  bool have_ = false;
  std::array<cv::Point2f, 4> smooth_{};
  cv::Size size_;
  int missing_ = 0, jumps_ = 0;
};

}  // namespace hf::nodes
