// true_screen: the synthetic world's own screen corners as a screen region (the lit display's
// TL, TR, BR, BL from GroundTruth; empty when no display is in view). A diagnostic stand-in for
// the screen-region stage: with it, what the fingertip and swipe stages do is measured apart
// from how well the screen was found (graphs/egocentric_swipe.true_screen.yaml), as
// graphs/ng2014_stereo_ar.true_silhouette.yaml does for the skin mask.
//
// Inputs: truth (GroundTruth), image (Mat, the frame: its size)   Outputs: quad (ScreenQuad)
//
//   - id: refined
//     type: true_screen
//     inputs: { truth: camera.truth, image: camera.frame }
#pragma once

#include "core/node.hpp"

namespace hf::synth {

class TrueScreen final : public Node {
 public:
  using Params = NoParams;
  static NodeSpec spec();
  void process(ProcessContext& ctx) override;
};

}  // namespace hf::synth
