// lack_finger_numbering: numbers the fingers 0 thumb .. 4 little and keeps the numbers (Lack 2014,
// Sec. 3.4.4, Fig. 3.18). Initialisation needs five fingers: they are ordered around the palm
// centre starting after the widest gap (the wrist), and the end with the wider gap to its
// neighbour is the thumb (`thumb_side` can fix it instead); the joint map (each base joint's angle
// around the palm centre) and the wrist direction (the middle of the widest gap) are stored; the
// widest gap must be at least `min_wrist_gap_deg`. Afterwards, each frame:
//  - a cluster whose joint lies in a sector `wrist_sector_deg` wide centred on the wrist
//    direction (the forearm at the segment's edge) is no finger (the thesis' "boundary
//    constraints");
//  - Algorithm 5: a numbered finger takes the observation whose centroid moved less than
//    `track_px` (thesis: 15 px), nearest pairs first;
//  - Algorithm 6: a finger without one is still there when its last centroid lies inside a
//    cluster's outline (polygon test), otherwise it is hidden;
//  - reappearing fingers: one new cluster and one hidden finger match directly; with several, the
//    joint map (rotated by how the visible fingers' joints turned, the thumb's excepted)
//    estimates the hidden fingers' joints and the assignment with the smallest total angular
//    distance to the new clusters' joints is chosen (all permutations; at most 5! = 120). A finger
//    that reappeared less than `settle_frames` frames ago takes part again (a finger still emerging
//    from behind the palm has an unreliable PCA joint), so its number is final once it is out;
//  - Algorithm 7: visible fingers must be in angular order, counted from the wrist; if not, their
//    numbers are sorted;
//  - `hide_settling` (default on): a finger that reappeared less than `settle_frames` frames ago
//    is reported without a number (not visible, as a hidden finger is) while its number may still
//    change, so that no provisional wrong number is shown — better no number than a wrong one (the
//    thesis fails a test when "a single finger is falsely assigned during the procedure"). The
//    tracking itself is unchanged. Fingers numbered by an initialisation are shown at once.
// Five visible fingers (outside the wrist sector) re-initialise; `lost_frames` frames without a
// palm forget the hand.
// Serial: it keeps state across frames.
//
// Inputs: joints (BaseJoints), palm (PalmCircle)
// Outputs: fingers (NumberedFingers; empty while there is no palm)
// Parameters: track_px, thumb_side (auto|left|right), lost_frames, settle_frames, hide_settling,
// wrist_sector_deg, min_wrist_gap_deg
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
  int settle_frames = 8;
  bool hide_settling = true;
  double wrist_sector_deg = 100;
  double min_wrist_gap_deg = 90;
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
  // How far the hand turned since the joint map: the mean angle change of the settled fingers
  // other than the thumb in `match` (finger -> observation, -1: none); 0 without one.
  double turn_of(const std::vector<FingerObservation>& obs, const std::array<int, kFingers>& match,
                 const PalmCircle& palm) const;
  bool in_wrist_sector(const FingerObservation& o, const PalmCircle& palm, double turn) const;

  Params p_;
  bool initialised_ = false;
  int direction_ = 0;  // +1: numbers grow with the angle around the palm centre, -1: they fall
  int missing_ = 0;
  std::array<NumberedFinger, kFingers> finger_{};
  std::array<double, kFingers> map_angle_{};     // the joint map (radians)
  std::array<int, kFingers> age_{};              // frames visible since reappearing (max settle)
  double wrist_angle_ = 0, wrist_half_gap_ = 0;  // radians
};

}  // namespace hf::lack
