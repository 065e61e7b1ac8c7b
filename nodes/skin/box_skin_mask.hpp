// box_skin_mask: the hand's pixels inside each hand box, by a colour model learnt from that hand
// and its own surroundings (no fixed skin box: eq. (1)'s misses dark, reddish, grey or coloured-lit
// skin and takes in wood and faces, IoU 0.20 on the Padova masks). Per box:
//   1. colours: Y in luma_bins, Cr and Cb in chroma_bins each (skin's chroma moves with its
//      luminance: a shadowed and a lit part of one hand fall in different Y bins);
//   2. the box's colour histogram is a mixture a H + (1 - a) B of the hand's (H, unknown) and the
//      background's; B is the histogram of the ring around the box (ring_frac of the box's longer
//      side, other boxes excluded). H = (box - (1 - a) B)+, normalised; a pixel's posterior of
//      hand is a H / (a H + (1 - a) B); a, the hand's share of the box, is re-estimated as the
//      mean posterior (em_iterations times, from 0.5). A colour the surroundings explain as well
//      as the box is background whatever its hue, so a face beside the hand is not skin;
//   3. refine_iterations of GrabCut on the ring's crop, started from step 2 (posterior > 0.5
//      probable hand, else probable background; outside the box background): the hand's edges
//      follow the image's. GrabCut can collapse where hand and surroundings look alike (a hand on
//      a face): when its area in the box leaves [min_keep, max_grow] x step 2's, step 2 stands.
// Boxes come from a detector (skin_hand_boxes, a palm detector) or a dataset (hand_box_files).
// No box = an empty mask (all 0), not an error.
//
// Inputs: image (Mat 8UC3 BGR), boxes (HandBoxes)   Outputs: mask (Mat 8UC1, 255 = hand)
// Parameters: luma_bins, chroma_bins, ring_frac, em_iterations, refine_iterations, min_keep,
//   max_grow
//
//   - id: skin
//     type: box_skin_mask
//     inputs: { image: camera.image, boxes: boxes.boxes }
//     params: { luma_bins: 4, chroma_bins: 16, ring_frac: 0.3, refine_iterations: 3 }
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/node.hpp"

namespace hf::nodes {

struct BoxSkinMaskParams {
  int luma_bins = 4, chroma_bins = 16;
  double ring_frac = 0.3;
  int em_iterations = 10, refine_iterations = 3;
  double min_keep = 0.5, max_grow = 1.6;
};

// Step 2 alone for one box (8UC1 0/255, the box's size): the mixture posterior above 0.5.
// `all_boxes` are excluded from the background sample.
cv::Mat box_colour_posterior(const cv::Mat& bgr, const cv::Rect& box,
                             const std::vector<cv::Rect>& all_boxes, const BoxSkinMaskParams& p);

// The whole node: every box's hand, OR-ed into one image-sized mask.
cv::Mat box_skin_mask(const cv::Mat& bgr, const std::vector<cv::Rect>& boxes,
                      const BoxSkinMaskParams& p);

class BoxSkinMask final : public Node {
 public:
  using Params = BoxSkinMaskParams;
  static NodeSpec spec();
  explicit BoxSkinMask(const Params& p);
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
