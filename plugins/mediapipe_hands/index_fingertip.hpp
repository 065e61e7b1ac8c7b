// mp_index_fingertip: the index fingertip (landmark 8) of MediaPipe hand landmarks as the
// hf::Fingertip the classical chain's pointing_fingertip produces, so the model chain can replace
// it (graphs/egocentric_swipe.mediapipe.yaml). Confidence = the hand presence. With `region`
// connected the tip must lie inside the screen quad (else: no fingertip); while it is empty (no
// screen found) there is no tip when require_region is set.
// Label-convention adapter (not a model change): a dataset may mark "the fingertip" elsewhere on
// the finger than MediaPipe's landmark 8. `tip_along` moves the point along the DIP -> TIP
// direction (landmarks 7 -> 8) by that fraction of the segment's length (negative: back towards
// the DIP), `tip_across` across the finger by a fraction of the same length: positive is to the
// right of the DIP -> TIP direction on screen (clockwise) for a hand of handedness < 0.5
// (MediaPipe's "Left"), to its left for the other hand, so a mirrored image gets the mirrored
// offset. 0/0 = MediaPipe's landmark 8. Both are fractions of the finger's own segment, so they
// scale with the hand's size and turn with the finger. The region test uses the adapted point.
// graphs/egocentric_swipe.mediapipe_real.yaml sets them to TI1K's convention (fitted on its
// even-numbered images).
// `min_extension` > 0: a tip only while the index points, i.e. the tip (8) lies at least that
// many palm lengths (wrist 0 -> middle knuckle 9) from the index knuckle (5); an extended index
// measures ~0.9-1.0, a curled one < 0.35. On motion-blurred video frames the model sometimes
// folds the index into the fist for a few frames: the "tip" then jumps to the knuckles.
//
// Inputs: landmarks (HandLandmarks), region (optional ScreenQuad)   Outputs: tip (Fingertip)
// Parameters: min_presence, require_region, tip_along, tip_across, min_extension
//
//   - id: tip_raw
//     type: mp_index_fingertip
//     inputs: { landmarks: hand.landmarks, region: roi.region }
//     params: { tip_along: 0.0, tip_across: 0.0 }
#pragma once

#include "core/node.hpp"

namespace handflow::mp {

struct IndexFingertipParams {
  double min_presence = 0.0;
  bool require_region = false;
  double tip_along = 0.0;
  double tip_across = 0.0;
  double min_extension = 0.0;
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
