// hand_features: fingertips, finger gaps and palm centre of one view (Ng, Tan, Wong, 000_...,
// Sec. III-C, Fig. 4), and the labels of the thumb tip and middle fingertip (Sec. III-D).
//
// - Convexity defects deeper than defect_depth_px (20 px) are kept (their farthest points are the
//   `defects`); each fingertip is the mean of the hull vertices between consecutive kept defects.
//   Of those means only finger-like ones are tips: the hull vertices lie within
//   tip_spread_ratio * r of their mean (a finger end, not the wide wrist/arm cut) and the mean lies
//   farther than tip_distance_ratio * r from the palm centre (r: palm radius), and none touches
//   the image border (the forearm cut by the frame edge).
// - Palm centre: the maximum of the distance transform of the filled contour, searched only inside
//   the box spanned by the convexity points (the defects' farthest points), so the arm is not
//   taken for the palm (Fig. 4c/d). Fewer than two defects: the whole contour.
// - Labels (needs >= 3 tips): order the tips by angle around the palm centre, starting after the
//   widest angular gap (the wrist side); the thumb is the end of that sequence with the larger
//   angular gap to its neighbour (the thumb stands apart from the index finger); the middle
//   fingertip is the third tip counted from the thumb's end (thumb, index, middle).
//
// Inputs: contour (HandContour)   Outputs: features (HandFeatures2D; empty when contour is empty)
// Parameters: defect_depth_px, tip_spread_ratio, tip_distance_ratio
//
//   - id: features_left
//     type: hand_features
//     inputs: { contour: contour_left.contour }
//     params: { defect_depth_px: 20 }
#pragma once

#include "core/node.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

struct HandFeaturesParams {
  double defect_depth_px = 20;
  double tip_spread_ratio = 0.5;
  double tip_distance_ratio = 1.7;
};

// The features of a contour (exposed for tests and other graphs).
// `image`: the image size; hull vertices on its border belong to a cut (the arm leaving the
// image), never to a fingertip ({} = no such check).
HandFeatures2D extract_hand_features(const std::vector<cv::Point>& contour,
                                     const HandFeaturesParams& p, cv::Size image = {});
// The labelling rule above on given tips and palm centre; sets f.thumb and f.middle.
void label_thumb_middle(HandFeatures2D& f);

class HandFeatures final : public Node {
 public:
  using Params = HandFeaturesParams;
  static NodeSpec spec();
  explicit HandFeatures(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
