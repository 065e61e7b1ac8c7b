// swipe_overlay: what the egocentric system shows (002_..., Fig. 12, 13): the frame with the
// screen region (the corner-defined boundary), the fingertip, and the last swipe command for
// show_s seconds after it. Every input but the image is optional, so the same node draws the
// detected corners alone (the real screen frames). Serial: it remembers the last event.
//
// Inputs: image (Mat 8UC3), region (optional ScreenQuad), tip (optional Fingertip),
//   event (optional SwipeEvent)   Outputs: image (Mat 8UC3)
// Parameters: show_s, thickness
//
//   - id: overlay
//     type: swipe_overlay
//     inputs: { image: camera.frame, region: roi.region, tip: tip.tip, event: swipe.event }
#pragma once

#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct SwipeOverlayParams {
  double show_s = 0.6;
  int thickness = 2;
};

class SwipeOverlay final : public Node {
 public:
  using Params = SwipeOverlayParams;
  static NodeSpec spec();
  explicit SwipeOverlay(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override { label_.clear(); }

 private:
  Params p_;
  std::string label_;
  double label_t_ = 0;
};

}  // namespace hf::nodes
