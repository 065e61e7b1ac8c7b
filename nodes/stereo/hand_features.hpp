// hand_features: fingertips, finger gaps and palm centre of one view (Ng, Tan, Wong, 000_...,
// Sec. III-C, Fig. 4), and the labels of the thumb tip and middle fingertip (Sec. III-D).
//
// - Convexity defects deeper than defect_depth_px (20 px) are kept (their farthest points are the
//   `defects`); each fingertip is the mean of the hull vertices between consecutive kept defects.
//   Of those means only finger-like ones are tips: the hull vertices lie within
//   tip_spread_ratio * r of their mean (a finger end, not the wide wrist/arm cut) and the mean lies
//   farther than tip_distance_ratio * r from the palm centre (r: palm radius), and none touches
//   the image border (the forearm cut by the frame edge).
// - tip: hull_mean is the paper's fingertip, the mean of those hull vertices. It sits inside the
//   finger end (the hull vertices run down the finger's sides: on the diagonal thumb by ~7 px), so
//   the default, tip: apex (a deviation from the paper), takes the finger end along the finger's
//   axis: the finger's contour points between the two defects' farthest points and outside 1.2
//   palm radii, their major axis (PCA) oriented away from the palm, the extreme point along it
//   refined by a parabola t(s) through the points within 4 px of the extreme, plus half a pixel
//   (contour pixels lie inside the silhouette edge). The hull mean still decides what is a tip.
// - distal_ratio (an addition; 0 = off): the axis is then re-aimed at the finger's end: the major
//   axis of the finger's contour points within distal_ratio palm radii of the apex (twice; not
//   when it turns by more than 30 deg, as it can when only the rounded end is that near), and the
//   apex found again along it. A bent finger's major axis runs between its segments, and the
//   extreme point along it lies on the side of the rounded end: on the synthetic hand's thumb,
//   with its true silhouette, 4.2 px across the finger (0.57 px with distal_ratio 0.9; 0.6 leaves
//   it, 1.2 gives 1.96). With eq. (1)'s fixed skin box the thumb's shaded side was missing, which
//   had hidden most of that error (cube 3.91 -> 3.98 px with it); graphs/ng2014_stereo_ar.yaml
//   uses 0.9 since its skin masks adapt to the hand (skin_mask adapt), see the graph's comments.
// - Palm centre: the maximum of the distance transform of the filled contour, searched only inside
//   the box spanned by the convexity points (the defects' farthest points), so the arm is not
//   taken for the palm (Fig. 4c/d). Fewer than two defects: the whole contour. The maximum is a
//   plateau on a flat palm; its centroid (values within plateau_px of the maximum) is stable
//   between the two views, where the argmax alone jumps by pixels (= millimetres of depth). The
//   transform is evaluated only inside that box, and there only on the rows that can reach the
//   plateau (exactly the same maximum and centroid: box_distance_peak).
// - notch_fill_px (an addition, part of the paper's loosely specified clean-up; 0 = off): before
//   the transform, convexity defects at most this deep are filled up to their hull chord. Skin
//   missed in shade (the palm-wrist junction) leaves such shallow notches in the palm's side, and
//   a notch pushes the distance maximum away from it (towards the fingers). Set it to
//   defect_depth_px to fill every defect that is not a finger gap. Only the palm centre uses the
//   filled shape; tips and defects come from the contour as it is.
// - Labels (needs >= 3 tips): order the tips by angle around the palm centre, starting after the
//   widest angular gap (the wrist side); the thumb is the end of that sequence with the larger
//   angular gap to its neighbour (the thumb stands apart from the index finger); the middle
//   fingertip is the third tip counted from the thumb's end (thumb, index, middle).
// - closed_middle (an addition): with the fingers held together the gaps between them are too
//   shallow to be defects, so the hull between two deep defects spans several fingers and no
//   finger-like tip (or fewer than three) is found, and nothing is labelled. Then the middle
//   fingertip alone is labelled (the thumb stays -1, so no pose is built from it): the contour
//   point farthest from the palm centre (the middle finger is the longest; beyond
//   tip_distance_ratio palm radii, not on the image border, and on the side of the palm centre
//   away from where the contour runs along the image border: the arm's cut), refined as `tip` says
//   on the contour points within half a palm radius of it, along the direction from the palm
//   centre. It is appended to `tips`.
//
// Inputs: contour (HandContour)   Outputs: features (HandFeatures2D; empty when contour is empty)
// Parameters: defect_depth_px, tip_spread_ratio, tip_distance_ratio, tip, plateau_px,
//   closed_middle, notch_fill_px, distal_ratio
//
//   - id: features_left
//     type: hand_features
//     inputs: { contour: contour_left.contour }
//     params: { defect_depth_px: 20 }
#pragma once

#include <string>

#include "core/node.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

struct HandFeaturesParams {
  double defect_depth_px = 20;
  double tip_spread_ratio = 0.5;
  double tip_distance_ratio = 1.7;
  std::string tip = "apex";
  double plateau_px = 1.0;
  bool closed_middle = true;
  double notch_fill_px = 0;
  double distal_ratio = 0;
};

// The finger contour points outside kApexPalmRatio palm radii from the palm centre define the
// finger; the apex fit uses those within kApexBandPx of its extreme.
inline constexpr double kApexPalmRatio = 1.2;
inline constexpr double kApexBandPx = 4.0;

// The apex of the finger between contour indices `from` and `to` (the farthest points of the
// defects on either side, cyclic): see the header block. `initial` (the hull-vertex mean) orients
// the axis and is returned when the finger has too few contour points. radial_axis: the axis is
// the direction from the palm centre to `initial` instead of the points' major axis (for a
// contour piece spanning the ends of several touching fingers, whose major axis runs across).
// distal_ratio > 0: the axis re-aimed at the finger's end (see the header block).
cv::Point2f finger_apex(const std::vector<cv::Point>& contour, int from, int to, cv::Point2f palm,
                        float palm_radius, cv::Point2f initial, bool radial_axis = false,
                        double distal_ratio = 0);

// closed_middle: the middle fingertip of a hand whose fingers touch (see the header block).
void closed_middle_tip(const std::vector<cv::Point>& contour, cv::Size image,
                       const HandFeaturesParams& p, HandFeatures2D& f);
// The Euclidean distance transform of `fill` (8UC1, 0 = background) at the pixels of `box` only
// (32F, box-sized): cv::distanceTransform(DIST_L2, DIST_MASK_PRECISE)(box), for a fraction of
// the work when the box is small. `fill` needs a background pixel (else all values are "far").
cv::Mat box_distance_transform(const cv::Mat& fill, cv::Rect box);
// The maximum of that transform inside `box` and the centroid (in fill coordinates) of the box
// pixels within plateau_px of it (and their count), as minMaxLoc and moments of
// box_distance_transform(fill, box) give them, but with the row envelope run on every 8th box
// row and on those rows between whose bound (the distance changes by at most one per pixel of
// displacement) reaches the plateau: a few rows around the palm's peak instead of all.
struct DistancePeak {
  float max = 0;
  cv::Point2d centroid;
  int count = 0;
};
DistancePeak box_distance_peak(const cv::Mat& fill, cv::Rect box, double plateau_px);

// `poly` (a closed polygon) without the points inside straight runs of equal steps: the corners of
// a pixel chain (findContours' CHAIN_APPROX_NONE) as CHAIN_APPROX_SIMPLE keeps them. fillPoly of
// the corners gives the same pixels as of the whole chain (tested), with a fraction of the edges.
// Fewer than 3 corners: `poly` as it is.
void straight_runs_joined(const std::vector<cv::Point>& poly, std::vector<cv::Point>& out);
// The features of a contour (exposed for tests and other graphs).
// `image`: the image size; hull vertices on its border belong to a cut (the arm leaving the
// image), never to a fingertip ({} = no such check).
// `hull`: the contour's hull as hand_contour computed it (HandContour::hull), or nullptr.
HandFeatures2D extract_hand_features(const std::vector<cv::Point>& contour,
                                     const HandFeaturesParams& p, cv::Size image = {},
                                     const std::vector<int>* hull = nullptr);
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
