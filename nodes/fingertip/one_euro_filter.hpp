// one_euro_filter: temporal smoothing of the fingertip (002_..., Sec. II-F/III-D; the public code
// uses an EMA of weight 0.3, which lags a fast swipe as much as it steadies a hovering finger).
// The One-Euro filter (Casiez, Roussel, Vogel, CHI 2012; nodes/filter/one_euro.hpp) is a
// first-order low-pass whose cutoff rises with the speed. dt comes from the media time. A gap
// longer than max_gap_s (or a reset) restarts the filter at the next measurement; frames without
// a fingertip emit nothing.
//
// Inputs: tip (Fingertip)   Outputs: tip (Fingertip, smoothed)
// Parameters: min_cutoff (Hz), beta (1/px), d_cutoff (Hz), max_gap_s
//
//   - id: tip
//     type: one_euro_filter
//     inputs: { tip: tip_raw.tip }
//     params: { min_cutoff: 1.5, beta: 0.02 }
#pragma once

#include <opencv2/core.hpp>

#include "core/node.hpp"
#include "nodes/filter/one_euro.hpp"

namespace hf::nodes {

struct OneEuroFilterParams {
  double min_cutoff = 1.5, beta = 0.02, d_cutoff = 1.0;
  double max_gap_s = 0.3;
};

class OneEuroFilter final : public Node {
 public:
  using Params = OneEuroFilterParams;
  static NodeSpec spec();
  explicit OneEuroFilter(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override { filter_.reset(); }

 private:
  Params p_;
  OneEuro<cv::Point2d> filter_;
};

}  // namespace hf::nodes
