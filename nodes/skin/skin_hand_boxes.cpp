#include "nodes/skin/skin_hand_boxes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec SkinHandBoxes::spec() {
  return SpecBuilder<SkinHandBoxes>("skin_hand_boxes", "skin")
      .summary(
          "Hand boxes from a coarse skin mask: the largest connected components, grown a "
          "little; none large enough = no hand.")
      .reference("issue 23 (boxes for box_skin_mask)")
      .input<cv::Mat>("mask", "8UC1 coarse skin mask", {"8UC1"})
      .output<HandBoxes>("boxes", "largest first; empty = no hand")
      .param(&Params::min_area_frac, "min_area_frac",
             "smallest component, as a fraction of the image", 0, 1)
      .param(&Params::max_hands, "max_hands", "most boxes", 1, 64)
      .param(&Params::grow_frac, "grow_frac", "each box grown by this fraction of its longer side",
             0, 2)
      .parallel()
      .example(
          "- id: boxes\n  type: skin_hand_boxes\n  inputs: { mask: coarse.mask }\n"
          "  params: { min_area_frac: 0.01, max_hands: 2, grow_frac: 0.1 }")
      .build();
}

HandBoxes skin_hand_boxes(const cv::Mat& mask, const SkinHandBoxesParams& p) {
  CV_Assert(mask.type() == CV_8UC1);
  HandBoxes out;
  if (mask.empty()) return out;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask != 0, labels, stats, centroids, 8, CV_32S);
  std::vector<int> order(static_cast<size_t>(std::max(n - 1, 0)));
  std::iota(order.begin(), order.end(), 1);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  const double min_area = p.min_area_frac * static_cast<double>(mask.total());
  const cv::Rect all({0, 0}, mask.size());
  for (int l : order) {
    if (static_cast<int>(out.boxes.size()) >= p.max_hands) break;
    if (stats.at<int>(l, cv::CC_STAT_AREA) < min_area) break;
    const cv::Rect r(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                     stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    const int g = static_cast<int>(std::lround(p.grow_frac * std::max(r.width, r.height)));
    out.boxes.push_back(cv::Rect(r.x - g, r.y - g, r.width + 2 * g, r.height + 2 * g) & all);
  }
  return out;
}

void SkinHandBoxes::process(ProcessContext& ctx) {
  HandBoxes b = skin_hand_boxes(require_mat(ctx, "mask", CV_8UC1), p_);
  if (!b.boxes.empty()) ctx.emit("boxes", std::move(b));
}

HF_REGISTER_NODE(SkinHandBoxes)

}  // namespace hf::nodes
