// mp_index_fingertip: the index fingertip (landmark 8) of MediaPipe hand landmarks as the
// hf::Fingertip the classical chain's pointing_fingertip produces, so the model chain can replace
// it (graphs/egocentric_swipe.mediapipe.yaml). Confidence = the hand presence. With `region`
// connected the tip must lie inside the screen quad (else: no fingertip); while it is empty (no
// screen found) there is no tip when require_region is set.
//
// Inputs: landmarks (HandLandmarks), region (optional ScreenQuad)   Outputs: tip (Fingertip)
// Parameters: min_presence, require_region
//
//   - id: tip_raw
//     type: mp_index_fingertip
//     inputs: { landmarks: hand.landmarks, region: roi.region }
#pragma once

#include "core/node.hpp"

namespace handflow::mp {

struct IndexFingertipParams {
  double min_presence = 0.0;
  bool require_region = false;
};

class IndexFingertipNode final : public hf::Node {
 public:
  using Params = IndexFingertipParams;
  static hf::NodeSpec spec();
  explicit IndexFingertipNode(const Params& p) : p_(p) {}
  void process(hf::ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace handflow::mp
