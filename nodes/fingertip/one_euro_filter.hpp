// one_euro_filter: temporal smoothing of the fingertip (002_..., Sec. II-F/III-D; the public code
// uses an EMA of weight 0.3, which lags a fast swipe as much as it steadies a hovering finger).
// The One-Euro filter (Casiez, Roussel, Vogel, CHI 2012; nodes/filter/one_euro.hpp) is a
// first-order low-pass whose cutoff rises with the speed. dt comes from the media time. A gap
// longer than max_gap_s (or a reset) restarts the filter at the next measurement; frames without
// a fingertip emit nothing. With max_jump_px > 0, a measurement farther than that from the last
// output is held back (nothing emitted on its frame): when the next measurement lies within
// max_jump_px of it, the jump is confirmed, a lost track (a detector switching to another blob),
// and the filter restarts there, unsmoothed, so that swipe_detector's max_step sees the jump;
// when the next one is back near the track, the held one was a one-frame outlier and is dropped.
//
// Inputs: tip (Fingertip)   Outputs: tip (Fingertip, smoothed)
// Parameters: min_cutoff (Hz), beta (1/px), d_cutoff (Hz), max_gap_s, max_jump_px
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
  double max_jump_px = 0;
};

class OneEuroFilter final : public Node {
 public:
  using Params = OneEuroFilterParams;
  static NodeSpec spec();
  explicit OneEuroFilter(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override {
    filter_.reset();
    have_last_ = have_held_ = false;
  }

 private:
  Params p_;
  OneEuro<cv::Point2d> filter_;
  bool have_last_ = false, have_held_ = false;
  cv::Point2d last_, held_;
};

}  // namespace hf::nodes
