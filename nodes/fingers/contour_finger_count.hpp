// contour_finger_count: extended fingers from a hand's silhouette, by the palm circle (the
// classical count on a skin contour; the palm as the largest inscribed circle, as Lack 2014
// Sec. 4.3 finds the palm centre by the distance transform). Per hand box:
//   1. the largest outer contour of the mask inside the box (area >= min_area_px, else no hand);
//   2. the palm: the maximum of the distance transform of the filled contour (centre c, radius r);
//   3. the contour's runs outside the circle of radius circle_ratio r around c: each run is a
//      protrusion of one finger or several held together: its tips are the peaks of the distance
//      from c along it that stand out by valley_depth r from the notches beside them and reach
//      past 1.05 x the circle. A run of k tips holds k fingers when it is narrower than
//      k max_width r where it crosses the circle (its two ends' distance), wider than min_width r
//      (a notch) and does not touch the image border (the forearm enters from the border); a
//      wider run is the wrist or the forearm;
//   4. which finger: by angle around c, measured from the hand's axis (c away from the wrist:
//      the mean of the contour's border points, else the widest run, else the image's down). A
//      tip more than thumb_angle_deg off the axis with no other tip within thumb_gap_deg is the
//      thumb; the others are index, middle, ... in angular order away from it (no thumb: from
//      the side farther from the axis). A silhouette shows no more than this (the count is what
//      the evaluation scores).
// A frame with no box or no hand contour emits nothing (no invented count).
//
// Inputs: mask (Mat 8UC1), boxes (HandBoxes)   Outputs: counts (FingerCounts)
// Parameters: min_area_px, circle_ratio, min_width, max_width, valley_depth, thumb_angle_deg,
//   thumb_gap_deg
//
//   - id: count
//     type: contour_finger_count
//     inputs: { mask: skin.mask, boxes: boxes.boxes }
//     params: { circle_ratio: 1.8, min_width: 0.25, max_width: 1.0 }
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/node.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

struct ContourFingerCountParams {
  double min_area_px = 400;
  double circle_ratio = 1.8;
  double min_width = 0.25, max_width = 1.0;
  double valley_depth = 0.45;
  double thumb_angle_deg = 50, thumb_gap_deg = 30;
};

// Steps 2-4 on one hand contour in an image of `size`.
FingerCount count_fingers_on_contour(const std::vector<cv::Point>& contour, cv::Size size,
                                     const ContourFingerCountParams& p);

// Steps 1-4 for one box of `mask`; nothing when the box holds no hand contour.
std::optional<FingerCount> count_fingers_in_box(const cv::Mat& mask, const cv::Rect& box,
                                                const ContourFingerCountParams& p);

class ContourFingerCount final : public Node {
 public:
  using Params = ContourFingerCountParams;
  static NodeSpec spec();
  explicit ContourFingerCount(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
