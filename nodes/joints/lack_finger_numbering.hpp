// lack_finger_numbering: numbers the fingers 0 thumb .. 4 little and keeps the numbers (Lack 2014,
// Sec. 3.4.4, Fig. 3.18). Initialisation needs five fingers: they are ordered around the palm
// centre starting after the widest gap (the wrist), and the end with the wider gap to its
// neighbour is the thumb (`thumb_side` can fix it instead); the joint map (each base joint's angle
// around the palm centre) and the wrist direction (the middle of the widest gap) are stored; the
// widest gap must be at least `min_wrist_gap_deg` (170: the five base joints lie on one side of
// the palm, so a narrower gap means one of the five is no finger — on real depth, the forearm's end
// where the segmentation band cut it). Afterwards, each frame:
//  - a cluster whose joint lies in a sector `wrist_sector_deg` wide centred on the wrist
//    direction (the forearm at the segment's edge) is no finger (the thesis' "boundary
//    constraints"); the wrist turns with the hand, by the settled fingers found again by centroid;
//    between frames further apart than one at `fps` (a recording keeping every 20th frame) a hand
//    can turn beyond track_px, so there, when no settled finger is found again, or when the
//    centroids' turn lays the observations badly on the joint map (over kFollowRad a finger) and
//    their own best fit clearly better (a finger's centroid landed on another's old place), that
//    best fit is the turn and the joint map numbers every finger (Algorithms 5 and 6 skipped), so
//    that a stale wrist direction neither drops a finger nor blocks the five of a
//    re-initialisation;
//  - Algorithm 5: a numbered finger takes the observation whose centroid moved less than
//    `track_px` (thesis: 15 px), nearest pairs first;
//  - Algorithm 6: a finger without one is still there when its last centroid lies inside a
//    cluster's outline (polygon test), otherwise it is hidden;
//  - reappearing fingers: one new cluster and one hidden finger match directly; with several, the
//    joint map (rotated by how the visible fingers' joints turned, the thumb's excepted)
//    estimates the hidden fingers' joints (turned as above) and the assignment with the smallest
//    total angular distance to the new clusters' joints is chosen (all permutations; at most 5! =
//    120). A finger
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
// palm forget the hand. Frame counts (settle_frames, lost_frames) are at `fps`: two calls further
// apart in media time (a recording that keeps every 20th frame) count the frames between them.
// Serial: it keeps state across frames.
//
// Inputs: joints (BaseJoints), palm (PalmCircle)
// Outputs: fingers (NumberedFingers; empty while there is no palm)
// Parameters: track_px, thumb_side (auto|left|right), lost_frames, settle_frames, hide_settling,
// wrist_sector_deg, min_wrist_gap_deg, fps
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
  double min_wrist_gap_deg = 170;
  double fps = 30;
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
  // `fallback_turn`: how far the hand turned when no settled finger is found again; `followed`:
  // centroid tracking (Algorithms 5, 6) followed the hand (otherwise the joint map numbers all).
  void track(const std::vector<FingerObservation>& obs, const PalmCircle& palm,
             double fallback_turn, bool followed);
  void forget();  // the hand: numbers, joint map, wrist (not the clock)
  // The cheapest injective assignment between `fingers` and the observations `fresh` by angular
  // distance of the joints to the map turned by `turn` (each pair's distance capped at `cap`); its
  // cost (radians), the pairs (finger, observation) into `pairs`.
  double assignment(const std::vector<FingerObservation>& obs, const std::vector<int>& fingers,
                    const std::vector<int>& fresh, const PalmCircle& palm, double turn,
                    std::vector<std::pair<int, int>>* pairs, double cap = 1e9) const;
  // The cost of laying all observations onto the map turned by `turn` (assignment()).
  double map_cost(const std::vector<FingerObservation>& obs, const PalmCircle& palm,
                  double turn) const;
  // The turn of the joint map that lays all observations best onto it.
  double aligned_turn(const std::vector<FingerObservation>& obs, const PalmCircle& palm) const;
  // How far the hand turned since the joint map: the mean angle change of the settled fingers
  // other than the thumb in `match` (finger -> observation, -1: none); 0 without one.
  double turn_of(const std::vector<FingerObservation>& obs, const std::array<int, kFingers>& match,
                 const PalmCircle& palm) const;
  // True when a settled finger other than the thumb is in `match` (turn_of has something to go by).
  bool turn_known(const std::array<int, kFingers>& match) const;
  bool in_wrist_sector(const FingerObservation& o, const PalmCircle& palm, double turn) const;

  Params p_;
  bool initialised_ = false;
  int direction_ = 0;  // +1: numbers grow with the angle around the palm centre, -1: they fall
  int missing_ = 0;
  int elapsed_ = 1;  // frames at `fps` since the previous call (from the media time)
  double last_time_s_ = 0;
  bool timed_ = false;
  std::array<NumberedFinger, kFingers> finger_{};
  std::array<double, kFingers> map_angle_{};     // the joint map (radians)
  std::array<int, kFingers> age_{};              // frames visible since reappearing (max settle)
  double wrist_angle_ = 0, wrist_half_gap_ = 0;  // radians
};

}  // namespace hf::lack
