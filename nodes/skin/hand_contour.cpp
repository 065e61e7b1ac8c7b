#include "nodes/skin/hand_contour.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/skin/convexity.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

NodeSpec HandContourNode::spec() {
  return SpecBuilder<HandContourNode>("hand_contour", "skin")
      .summary(
          "The hand contour of a skin mask: largest perimeter (or most finger-like defects) "
          "among contours with perimeter > 100 px and area > 300 px^2; else no hand.")
      .reference("Ng, Tan, Wong, Sec. III-B")
      .input<cv::Mat>("mask", "8UC1 skin mask", {"8UC1"})
      .optional_input<HandContour>(
          "track", "the previous frame's hand (this node's contour@prev): search only around it")
      .output<HandContour>("contour", "the hand candidate; empty = no hand")
      .param(&Params::min_perimeter, "min_perimeter", "smallest hand perimeter (px)", 0, 1e6)
      .param(&Params::min_area, "min_area", "smallest hand area (px^2)", 0, 1e8)
      .choice(&Params::select, "select", "how the hand is chosen among the candidates",
              {"largest_perimeter", "finger_defects", "largest_area"})
      .param(&Params::defect_depth_px, "defect_depth_px", "depth of a finger gap (px)", 0, 1000)
      .param(&Params::min_finger_defects, "min_finger_defects",
             "finger_defects: fewest finger gaps a hand must show", 0, 100)
      .param(&Params::track_margin_px, "track_margin_px",
             "track: the window is the previous hand's bounding box grown by this much (-1 = "
             "no window: the whole image)",
             -1, 10000)
      .parallel()
      .example(
          "- id: contour_left\n  type: hand_contour\n  inputs: { mask: skin_left.mask }\n"
          "  params: { select: largest_perimeter }")
      .build();
}

void HandContourNode::process(ProcessContext& ctx) {
  const cv::Mat& mask = require_mat(ctx, "mask", CV_8UC1);
  const cv::Rect all({0, 0}, mask.size());
  cv::Rect roi = track_window(ctx.get<HandContour>("track"), p_.track_margin_px, mask.size());
  if (roi.empty()) roi = all;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask(roi), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, roi.tl());
  const bool by_defects = p_.select == "finger_defects";
  const bool by_area = p_.select == "largest_area";
  int best = -1, best_defects = -1;
  double best_perimeter = 0, best_area = 0;
  std::vector<int> best_hull;
  for (size_t i = 0; i < contours.size(); ++i) {
    const double perimeter = cv::arcLength(contours[i], true);
    if (perimeter <= p_.min_perimeter) continue;
    const double area = cv::contourArea(contours[i]);
    if (area <= p_.min_area) continue;
    int defects = 0;
    std::vector<int> hull;
    if (by_defects) {
      Convexity cx = convexity(contours[i], p_.defect_depth_px);
      defects = static_cast<int>(cx.deep.size());
      if (defects < p_.min_finger_defects) continue;
      hull = std::move(cx.hull);
    }
    const bool better = by_defects ? (defects > best_defects ||
                                      (defects == best_defects && perimeter > best_perimeter))
                        : by_area  ? area > best_area
                                   : perimeter > best_perimeter;
    if (better) {
      best = static_cast<int>(i);
      best_defects = defects;
      best_perimeter = perimeter;
      best_area = area;
      best_hull = std::move(hull);
    }
  }
  if (best < 0) return;
  HandContour c;
  c.points = std::move(contours[best]);
  c.perimeter = best_perimeter;
  c.area = best_area;  // contourArea of these points, computed above
  if (by_defects) {
    c.finger_defects = best_defects;
    c.hull = std::move(best_hull);
  } else {
    Convexity cx = convexity(c.points, p_.defect_depth_px);
    c.finger_defects = static_cast<int>(cx.deep.size());
    c.hull = std::move(cx.hull);
  }
  c.image_size = mask.size();
  ctx.emit("contour", std::move(c));
}

HF_REGISTER_NODE(HandContourNode)

}  // namespace hf::nodes
