// lack_depth_angles: joint angles from the depth of each finger's pixels (an alternative to
// lack_joint_angles' Sec. 3.5 / Algorithms 8-10, same outputs, swappable with it; the thesis'
// method itself with `depth_fit: false`).
// Algorithms 8-9 measure the flexion from the 2D joint -> tip vector and the tip's depth; when the
// palm faces the camera and the fingers bend towards it, that chord sees the bend poorly. Here the
// finger model of nodes/synth/hand_model.hpp (phalanx lengths and radii, base joint on the palm
// mid-plane; the node's `phalanx_mm`, `phalanx_radius_mm`, `base_joint_mm` and `rest_splay_deg`,
// nodes/joints/finger_model.hpp, by default the synthetic hand's table) is fitted to each
// finger's depth pixels, back-projected with the intrinsics:
//  - palm plane: trimmed least squares through the palm disc's depth pixels (inner 80 %; fingers
//    curled in front of the palm are trimmed away; while >= 15 % of the pixels lie more than
//    `palm_behind_mm` behind that plane, as when folded fingers cover most of the disc, it
//    restarts from those: lateral_bend's fist had the mid-plane 25 mm in front of the base
//    joints, ~1 mm with it); the mid-plane of the base joints lies
//    `palm_half_thickness_mm` behind it (12: the model palm's 13 mm capsules seen as a plane ~1 mm
//    below their tops, calibrated on rendered model hands, see the tests);
//  - points: a visible finger's cluster pixels (the cluster whose tip is within `match_px` of the
//    numbered tip); a hidden finger's (Alg. 6) pixels within `corridor_mm` of the line it was last
//    seen on, in front of the palm by `raised_mm` or outside the palm circle (the line is kept
//    from frames where the finger's joint -> tip reaches `remember_extension` x the model
//    finger's length at the palm depth: a bending finger's chord is short and points elsewhere;
//    lateral_bend seeds 1-5 pooled, with palm_behind_mm, base/middle/top MAE: 0 -> 6.11/6.68/
//    6.20, 0.5 -> 4.91/5.02/4.64, 0.6 -> 4.69/4.96/4.73, 0.7 -> 4.61/4.68/4.44, 0.8 ->
//    4.54/4.73/4.33);
//  - per point: height above the mid-plane, distance along the finger (the in-plane PCA axis, or
//    the remembered line) from the model's base joint with a searched shift of up to
//    `offset_search_mm` (the palm centre's error) and distance across it; the cost is the truncated
//    (8 mm) squared distance of the points to the surface of the model's three capsules, plus
//    `free_space_weight` x the squared amount by which the model's surface lies in front of the
//    depth seen at its pixels (beyond 3 mm);
//  - prior: `coupling_weight` x (theta3 - middle_factor x theta2)^2 is added to the cost (base and
//    middle trade against each other along a ridge of nearly equal cost). lateral_bend seeds 1-5
//    pooled, base/middle/top MAE: 0 -> 5.82/7.29/7.07, 0.1 -> 5.78/7.19/6.93, 0.3
//    -> 5.72/7.04/6.72; 0.1 is the largest tried that keeps a clean render's uncoupled 55/30 bend
//    within 5 degrees (0.2 and 0.3 pull its middle joint 5.3-5.6 towards the coupling);
//  - search (default): the thesis' coupling first (middle = middle_factor x base, top = top_factor
//    x middle; base every 5 degrees x offset every offset_search_mm/2, then compass search, on
//    <= 32 points and free-space samples every 8 mm), then (`fit_middle`) base within 15 degrees x
//    middle every 10 (the same), the best cell refined by compass search on <= `max_points` over
//    base, middle, their ridge diagonal and the offset
//    (top = top_factor x middle: the short last phalanx cannot be told apart in the depth;
//    `fit_top` fits it too, which measured worse); the middle joint is limited to 100 degrees.
//    `dense_search` runs the previous dense grids instead (coarse on <= 80 points, fine on all;
//    ~6x the evaluations), the reference the fast search is tested against. The point term runs
//    on float SIMD (OpenCV universal intrinsics), the free-space look-ups are memoised per fit.
// Fits with an rms point distance above `max_rms_mm`, at the middle joint's limit, with fewer than
// `min_points` pixels, or without a remembered line keep Algorithms 8-10: the thumb and abduction
// always; hidden fingers then 85/75/75 (Alg. 9/10). Then a median over `median_window` frames
// (Sec. 3.5.2). Signs: positive flexion bends towards the palm side; with `palm_facing_camera`
// that is towards the camera (false: away from it, the back of the hand seen; no free-space term).
// Serial (the median and the remembered lines keep state).
//
// Inputs: fingers (NumberedFingers), clusters (FingerClusters, optional), depth (16UC1 mm,
//   optional: without it Algorithms 8-10 for every finger)
// Outputs: angles (HandAngles: every frame, the last estimate while there is no hand),
//   estimate (HandPoseEstimate, for JSONL; empty without a hand)
// Parameters: depth_fit, focal_px, cx, cy, thumb_rest_deg, middle_factor, top_factor, fit_middle,
//   palm_facing_camera, palm_half_thickness_mm, offset_search_mm, min_points, max_points,
//   match_px, hidden_from_depth, corridor_mm, raised_mm, free_space_weight, fit_top, max_rms_mm,
//   median_window, coupling_weight, dense_search, palm_behind_mm, remember_extension,
//   phalanx_mm, phalanx_radius_mm, base_joint_mm, rest_splay_deg (the finger model)
// Files: this node (lack_depth_angles.cpp), the finger fit (finger_flexion_fit.cpp), the palm
// plane (palm_plane_fit.cpp), their shared pinhole geometry (depth_geometry.hpp).
//
//   - id: angles
//     type: lack_depth_angles
//     inputs: { fingers: kalman.fingers, clusters: clusters.clusters, depth: camera.depth }
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <vector>

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"
#include "nodes/joints/finger_model.hpp"
#include "nodes/joints/lack_joint_angles.hpp"

namespace hf::lack {

struct DepthAnglesParams {
  bool depth_fit = true;  // false: Algorithms 8-10 for every finger (= lack_joint_angles)
  double focal_px = 525;
  double cx = 319.5;
  double cy = 239.5;
  double thumb_rest_deg = 39.2;  // Algorithm 8's theta1 (lack_joint_angles.hpp)
  double middle_factor = 0.9;
  double top_factor = 1.0;
  bool fit_middle = true;
  bool palm_facing_camera = true;
  double palm_half_thickness_mm = 12;
  double offset_search_mm = 10;
  int min_points = 25;
  int max_points = 240;
  double match_px = 25;
  bool hidden_from_depth = true;
  double corridor_mm = 9;
  double raised_mm = 3;
  double free_space_weight = 3;
  bool fit_top = false;
  double max_rms_mm = 3;
  int median_window = 5;
  double coupling_weight = 0.1;     // prior: + this x (middle - middle_factor x base)^2 (deg^2)
  double remember_extension = 0.7;  // hidden lines from chords >= this x the finger length
  double palm_behind_mm = 10;       // palm plane: the surface behind folded fingers (0 = off)
  bool dense_search = false;        // the dense grids (the fast search's reference, 5-8x slower)
  // The finger model fitted (nodes/joints/finger_model.hpp): by default the synthetic hand's.
  std::vector<double> phalanx_mm = default_finger_model().phalanx_mm;
  std::vector<double> phalanx_radius_mm = default_finger_model().phalanx_radius_mm;
  std::vector<double> base_joint_mm = default_finger_model().base_joint_mm;
  std::vector<double> rest_splay_deg = default_finger_model().rest_splay_deg;
};

// The finger model lists of `p`.
inline FingerModelLists finger_lists(const DepthAnglesParams& p) {
  return {p.phalanx_mm, p.phalanx_radius_mm, p.base_joint_mm, p.rest_splay_deg};
}

// A robust plane through 3D points: unit normal towards the camera (-z side) and a point on it.
struct Plane3 {
  cv::Vec3d normal{0, 0, -1};
  cv::Vec3d point{0, 0, 0};
};
// Trimmed least squares z = a x + b y + c; nullopt with fewer than 3 points. behind_mm > 0: while
// >= 15 % of the points lie more than behind_mm behind the plane (fingers folded over the palm
// cover the disc), the fit restarts from those and is refined on all (the farther surface).
std::optional<Plane3> fit_palm_plane(const std::vector<cv::Vec3d>& pts, double behind_mm = 0);

// The flexion (base, middle, top; degrees) of model finger `finger` (1..4) fitted to its surface
// points (camera mm) given the palm mid-plane (normal towards the palmar side... as seen: see
// palm_facing_camera) and the palm centre on the mid-plane. nullopt with too few points.
std::optional<hf::synth::FingerAngles> fit_finger_flexion(int finger,
                                                          const std::vector<cv::Vec3d>& pts,
                                                          const Plane3& mid_plane,
                                                          const DepthAnglesParams& p,
                                                          const cv::Vec3d* axis_hint = nullptr,
                                                          const cv::Mat* depth = nullptr);

class DepthAngles final : public Node {
 public:
  using Params = DepthAnglesParams;
  static NodeSpec spec();
  // Throws ConfigError when a finger model list has the wrong length.
  explicit DepthAngles(const Params& p) : p_(p), dims_(finger_model(finger_lists(p))) {}
  void process(ProcessContext& ctx) override;
  void reset() override {
    history_.clear();
    held_ = hf::synth::open_hand();
    seen_ = {};
    frame_ = {};
  }

 private:
  // Where a finger was last seen: base joint offset from the palm centre (mm at the palm depth)
  // and its image direction (joint -> tip).
  struct Seen {
    bool valid = false;
    cv::Point2f offset_mm, dir;
  };
  // The depth pixels of hidden finger f: in a corridor along its last seen line, raised above the
  // seen palm surface or outside the palm circle.
  void corridor(const cv::Mat& depth, const PalmCircle& palm, const Plane3& seen, const Plane3& mid,
                int f, std::vector<cv::Vec3d>& out) const;
  Params p_;
  hf::synth::HandDimensions dims_;  // the finger model of p_
  std::array<Seen, kFingers> seen_;
  ImageHandFrame frame_;  // the last frame's hand frame (lack_joint_angles.hpp)
  std::deque<hf::synth::HandAngles> history_;
  hf::synth::HandAngles held_ = hf::synth::open_hand();
};

}  // namespace hf::lack
