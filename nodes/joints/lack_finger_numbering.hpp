// lack_finger_numbering: numbers the fingers 0 thumb .. 4 little and keeps the numbers (Lack 2014,
// Sec. 3.4.4, Fig. 3.18). Initialisation needs five fingers: they are ordered around the palm
// centre starting after the widest gap (the wrist), and the end with the wider gap to its
// neighbour is the thumb (`thumb_side` can fix it instead); the joint map (each base joint's angle
// around the palm centre) is stored. Afterwards, each frame:
//  - Algorithm 5: a numbered finger takes the observation whose centroid moved less than
//    `track_px` (thesis: 15 px), nearest pairs first;
//  - Algorithm 6: a finger without one is still there when its last centroid lies inside a
//    cluster's outline (polygon test), otherwise it is hidden;
//  - reappearing fingers: one new cluster and one hidden finger match directly; with several, the
//    joint map (rotated by how the visible fingers' joints turned) estimates the hidden fingers'
//    joints and the assignment with the smallest total angular distance to the new clusters'
//    joints is chosen (all permutations; at most 5! = 120);
//  - Algorithm 7: visible fingers must be in angular order; if not, their numbers are sorted.
// Five visible fingers re-initialise; `lost_frames` frames without a palm forget the hand.
// Serial: it keeps state across frames.
//
// Inputs: joints (BaseJoints), palm (PalmCircle)
// Outputs: fingers (NumberedFingers; empty while there is no palm)
// Parameters: track_px, thumb_side (auto|left|right), lost_frames
//
//   - id: numbering
//     type: lack_finger_numbering
//     inputs: { joints: joints.joints, palm: palm.palm }
#pragma once

#include <string>

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct FingerNumberingParams {
  double track_px = 15;
  std::string thumb_side = "auto";
  int lost_frames = 5;
};

class FingerNumbering final : public Node {
 public:
  using Params = FingerNumberingParams;
  static NodeSpec spec();
  explicit FingerNumbering(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override;

 private:
  void initialise(const std::vector<FingerObservation>& obs, const PalmCircle& palm);
  void track(const std::vector<FingerObservation>& obs, const PalmCircle& palm);

  Params p_;
  bool initialised_ = false;
  int direction_ = 0;  // +1: numbers grow with the angle around the palm centre, -1: they fall
  int missing_ = 0;
  std::array<NumberedFinger, kFingers> finger_{};
  std::array<double, kFingers> map_angle_{};  // the joint map (radians)
};

}  // namespace hf::lack
