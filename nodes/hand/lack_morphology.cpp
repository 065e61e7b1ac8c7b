#include "nodes/hand/lack_morphology.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"

namespace hf::lack {

NodeSpec Morphology::spec() {
  return SpecBuilder<Morphology>("lack_morphology", "hand")
      .summary(
          "Dilate then erode the hand mask; cut unwanted dilations between neighbouring "
          "fingertips.")
      .reference("Lack 2014, Sec. 3.3 (Fig. 3.7), Sec. 3.6.2")
      .input<HandSegment>("segment", "the segmented hand")
      .optional_input<PalmCircle>("palm", "the previous frame's palm (@prev)")
      .optional_input<FingertipSet>("tips", "the previous frame's fingertips (@prev)")
      .output<HandSegment>("segment", "the repaired hand")
      .param(&Params::dilate_px, "dilate_px", "dilation kernel size (0 = none)", 0, 51)
      .param(&Params::erode_px, "erode_px", "erosion kernel size (0 = none)", 0, 51)
      .param(&Params::cut_px, "cut_px", "thickness of the cut lines (0 = no cutting)", 0, 10)
      .parallel()
      .example(
          "- id: morph\n  type: lack_morphology\n"
          "  inputs: { segment: segment.segment, palm: palm.palm@prev,\n"
          "            tips: tips.tips@prev }\n"
          "  params: { dilate_px: 5, erode_px: 5, cut_px: 2 }")
      .build();
}

void cut_dilations(cv::Mat& mask, const PalmCircle& palm, const std::vector<cv::Point2f>& tips,
                   int thickness) {
  if (tips.size() < 2 || thickness <= 0) return;
  // Neighbours are taken around the palm centre so the order of the input does not matter.
  std::vector<cv::Point2f> t = tips;
  const auto angle = [&](cv::Point2f p) {
    return std::atan2(p.y - palm.center.y, p.x - palm.center.x);
  };
  std::sort(t.begin(), t.end(), [&](cv::Point2f a, cv::Point2f b) { return angle(a) < angle(b); });
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    const cv::Point2f mid = (t[i] + t[i + 1]) * 0.5f;
    const cv::Point2f v = mid - palm.center;
    const float len = std::hypot(v.x, v.y);
    if (len <= palm.radius) continue;
    // Neighbours more than 90 degrees apart are the two ends of the hand, not adjacent fingers.
    const cv::Point2f a = t[i] - palm.center, b = t[i + 1] - palm.center;
    if (a.dot(b) <= 0) continue;
    const cv::Point2f start = palm.center + v * (palm.radius / len);
    cv::line(mask, start, mid, cv::Scalar(0), thickness, cv::LINE_8);
  }
}

void Morphology::process(ProcessContext& ctx) {
  const HandSegment* in = ctx.get<HandSegment>("segment");
  if (!in) return;
  check_mat(in->mask, CV_8UC1, "input 'segment' mask");
  HandSegment out = *in;
  // A closing reaches at most dilate_px beyond the hand and reads at most erode_px beyond that;
  // outside this box both the input and the dilated mask are 0, so working on it alone gives the
  // whole frame's result (at the image edge the box ends where the frame does).
  const int margin = std::max(p_.dilate_px, 0) + std::max(p_.erode_px, 0);
  const cv::Rect box = cv::Rect(mask_roi(*in).tl() - cv::Point(margin, margin),
                                mask_roi(*in).br() + cv::Point(margin, margin)) &
                       cv::Rect(0, 0, in->mask.cols, in->mask.rows);
  out.mask = pool_.zeros(in->mask.size(), box);
  out.roi = box;
  cv::Mat work = out.mask(box);
  in->mask(box).copyTo(work);
  if (p_.dilate_px > 0)
    cv::dilate(work, work,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {p_.dilate_px, p_.dilate_px}));
  if (p_.erode_px > 0)
    cv::erode(work, work, cv::getStructuringElement(cv::MORPH_ELLIPSE, {p_.erode_px, p_.erode_px}));
  const PalmCircle* palm = ctx.get<PalmCircle>("palm");
  const FingertipSet* tips = ctx.get<FingertipSet>("tips");
  if (palm && tips) cut_dilations(out.mask, *palm, tips->tips, p_.cut_px);
  ctx.emit("segment", std::move(out));
}

HF_REGISTER_NODE(Morphology)

}  // namespace hf::lack
