// stereo_triangulate: the palm centre, middle fingertip and thumb tip in 3D from their rectified
// disparity (Ng, Tan, Wong, 000_..., Sec. III-D, eq. (2)): [X Y Z W]^T = Q [x y d 1]^T with
// d = x_left - x_right and Q from stereoRectify; the point is (X/W, Y/W, Z/W), in the rectified
// left camera frame (mm).
//
// A pair is rejected (empty output, "no hand") unless both views are labelled, every feature has
// a positive disparity, the rows of corresponding features agree within max_row_diff_px (rectified
// views share epipolar lines), and the palm-to-middle-fingertip distance lies in
// [min_hand_mm, max_hand_mm] (a hand, not a skin-coloured blob with finger-like gaps).
//
// Disparity refinement (an addition to the paper, off with refine_px: 0): the contour features of
// the two views are found independently, and their disparity jitters by pixels (at 400 mm and a
// 60 mm baseline one pixel is ~5 mm of depth). With the rectified images connected, each
// feature's disparity is refined by normalised cross-correlation of a patch_px square of the left
// grey image along the same row of the right image, within +-refine_px of the feature disparity
// (sub-pixel by a parabola through the peak). Fingertip patches are moved inset_ratio palm radii
// towards the palm centre so they lie on the finger, not on the background behind its tip.
// palm_channel: cr correlates the palm patch in the Cr (chroma) channel instead of grey. The skin's
// specular highlights move between the two views (a highlight on a convex surface is a virtual
// image behind it), and a grey-level match follows them: on synthetic_stereo's palm_pose the grey
// palm disparity is 0.44 px short (~1.9 mm too far), in Cr 0.08 px; the fingertip patches stay
// grey (their Cr has too little texture: rotation error 2.7 -> 3.3 deg when they use it too).
// image_point: mean reprojects, for each feature, the mean of the left feature and the right one
// moved into the left view by the (refined) disparity, (x_l + x_r + d) / 2 and (y_l + y_r) / 2,
// instead of the left feature alone: each view's contour is segmented on its own, and the views
// see the hand's shading from 60 mm apart, so their errors partly differ and average out (on
// synthetic_stereo's palm_pose the cube error of seed 4 drops from 4.5 to 3.0 px, of seed 3 from
// 7.3 to 6.8 px; of seed 1, where both views' palm centres err the same way, it rises from 3.8 to
// 3.9 px). But the right view's palm centre carries a parallax bias (the true centre is on the
// left camera's line of sight; +3.3 px with the right view's true silhouette), so with skin masks
// close to the silhouette (skin_mask adapt) graphs/ng2014_stereo_ar.yaml uses left.
// right_raw (instead of right_image): the raw (distorted) right view; only the band of rows the
// patches use is rectified, with the calibration's maps (the same pixels as stereo_rectify's), so
// a graph that thresholds the right view's skin before rectifying (stereo_rectify interpolation:
// nearest on the mask) need not rectify the whole right colour image.
//
// Inputs: left, right (HandFeatures2D), left_image, right_image (Mat 8UC3 rectified, optional),
//   right_raw (Mat 8UC3 raw right view, optional)
// Outputs: points (HandFeatures3D)
// Parameters: calibration, max_row_diff_px, min_hand_mm, max_hand_mm, refine_px, patch_px,
//   inset_ratio, palm_channel, image_point
//
//   - id: points
//     type: stereo_triangulate
//     inputs: { left: features_left.features, right: features_right.features }
//     params: { calibration: stereo_rig.yml }
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

struct StereoTriangulateParams {
  std::string calibration = "stereo_rig.yml";
  double max_row_diff_px = 12;
  double min_hand_mm = 50, max_hand_mm = 160;
  int refine_px = 0;
  int patch_px = 15;
  double inset_ratio = 0.25;
  std::string palm_channel = "grey";
  std::string image_point = "left";
};

// The image channel a refinement patch is correlated in.
enum class PatchChannel { grey, cr };

// The disparity of left point `p` refined by NCC along its row of `right` within +-range of `d0`;
// d0 when the patch leaves an image or the correlation is flat. The images are grey (8UC1) or BGR
// (8UC3: only the patch and the search strip are converted, to grey or to Cr by `channel`; an
// 8UC1 pair is correlated as it is).
// cv::matchTemplate(image, templ, result, TM_CCOEFF_NORMED) for 8UC1 inputs (templ no larger than
// image), with the same normalisation and its special cases, but the sums exact in integers
// (OpenCV correlates by a DFT in float, so its scores differ in the 6th-7th digit) and no DFT plans
// for the tiny patches refinement correlates (~10x faster there). result: 32FC1.
void match_ccoeff_normed(const cv::Mat& image, const cv::Mat& templ, cv::Mat& result);

double refine_disparity(const cv::Mat& left, const cv::Mat& right, cv::Point2d p, double d0,
                        int range, int patch, PatchChannel channel = PatchChannel::grey);

// Eq. (2).
cv::Point3d reproject_eq2(const cv::Matx44d& Q, cv::Point2d left, double disparity);

class StereoTriangulate final : public Node {
 public:
  using Params = StereoTriangulateParams;
  static NodeSpec spec();
  explicit StereoTriangulate(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  cv::Matx44d Q_;
  cv::Mat right_map1_, right_map2_;  // the right view's rectification maps (for right_raw)
};

}  // namespace hf::nodes
