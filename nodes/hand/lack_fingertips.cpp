#include "nodes/hand/lack_fingertips.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"

namespace hf::lack {

NodeSpec Fingertips::spec() {
  return SpecBuilder<Fingertips>("lack_fingertips", "hand")
      .summary(
          "Fingertips: convex hull points filtered by the palm radius, the 20 px neighbour "
          "rule and the 10 degree rule; depth lookup with a neighbourhood search.")
      .reference("Lack 2014, Sec. 3.4.1, Fig. 3.10")
      .input<HandSegment>("segment", "the repaired hand mask")
      .input<PalmCircle>("palm", "the palm")
      .optional_input<cv::Mat>("depth", "16UC1 depth in mm")
      .output<FingertipSet>("tips", "fingertips in hull order with their depth")
      .param(&Params::min_tip_factor, "min_tip_factor",
             "tips are at least this many palm radii from the centre (thesis: 1)", 0, 10)
      .param(&Params::merge_px, "merge_px", "hull neighbours closer than this are one tip", 0, 200)
      .param(&Params::merge_deg, "merge_deg",
             "...unless this far apart around the palm centre (degrees)", 0, 180)
      .param(&Params::search_px, "search_px", "depth search radius around a tip", 0, 50)
      .param(&Params::depth_band_mm, "depth_band_mm",
             "a tip has a reading within this of the palm depth nearby, or is dropped", 1, 2000)
      .param(&Params::cut_margin_px, "cut_margin_px",
             "hull points this close to the segmentation disc edge are the cut, not tips", 0, 100)
      .param(&Params::max_tips, "max_tips", "keep at most this many (furthest from the palm)", 1,
             20)
      .parallel()
      .example(
          "- id: tips\n  type: lack_fingertips\n"
          "  inputs: { segment: morph.segment, palm: palm.palm, depth: camera.depth }")
      .build();
}

std::vector<cv::Point2f> find_fingertips(const HandSegment& seg, const PalmCircle& palm,
                                         const FingertipsParams& p) {
  check_mat(seg.mask, CV_8UC1, "segment mask");
  // The contours of the hand's box grown by one background pixel (clipped to the frame) are the
  // whole frame's, in the same order; tracing the frame would copy and scan 300 KiB a frame.
  const cv::Rect roi = mask_roi(seg);
  const cv::Rect box = cv::Rect(roi.x - 1, roi.y - 1, roi.width + 2, roi.height + 2) &
                       cv::Rect(0, 0, seg.mask.cols, seg.mask.rows);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(seg.mask(box).clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                   box.tl());
  if (contours.empty()) return {};
  size_t hand = 0;
  for (size_t i = 0; i < contours.size(); ++i)
    if (cv::contourArea(contours[i]) > cv::contourArea(contours[hand])) hand = i;
  const std::vector<cv::Point>& c = contours[hand];
  std::vector<int> hull;
  cv::convexHull(c, hull, false, false);
  const auto dist = [](cv::Point2f a, cv::Point2f b) { return std::hypot(a.x - b.x, a.y - b.y); };
  const auto ang = [&](cv::Point2f q) {
    return std::atan2(q.y - palm.center.y, q.x - palm.center.x);
  };
  // Candidates: far enough from the palm, not on the segmentation disc's cut or the image edge.
  std::vector<cv::Point2f> cand;
  for (int i : hull) {
    const cv::Point2f q = c[i];
    if (dist(q, palm.center) < p.min_tip_factor * palm.radius) continue;
    if (seg.radius_px > 0 && dist(q, seg.seed) > seg.radius_px - p.cut_margin_px) continue;
    if (q.x < 1 || q.y < 1 || q.x > seg.mask.cols - 2 || q.y > seg.mask.rows - 2) continue;
    cand.push_back(q);
  }
  if (cand.empty()) return {};
  const auto same_tip = [&](cv::Point2f a, cv::Point2f b) {
    double d = std::abs(ang(a) - ang(b)) * 180 / CV_PI;
    d = std::min(d, 360 - d);
    return dist(a, b) < p.merge_px && d < p.merge_deg;
  };
  // Groups of consecutive hull points; the hull is closed, so the last group may join the first.
  std::vector<std::vector<cv::Point2f>> groups{{cand[0]}};
  for (size_t i = 1; i < cand.size(); ++i) {
    if (same_tip(groups.back().back(), cand[i]))
      groups.back().push_back(cand[i]);
    else
      groups.push_back({cand[i]});
  }
  if (groups.size() > 1 && same_tip(groups.back().back(), groups.front().front())) {
    groups.front().insert(groups.front().end(), groups.back().begin(), groups.back().end());
    groups.pop_back();
  }
  std::vector<cv::Point2f> tips;
  for (const auto& g : groups)
    tips.push_back(*std::max_element(g.begin(), g.end(), [&](cv::Point2f a, cv::Point2f b) {
      return dist(a, palm.center) < dist(b, palm.center);
    }));
  if (static_cast<int>(tips.size()) > p.max_tips) {
    std::vector<cv::Point2f> by_dist = tips;
    std::sort(by_dist.begin(), by_dist.end(), [&](cv::Point2f a, cv::Point2f b) {
      return dist(a, palm.center) > dist(b, palm.center);
    });
    const float cut = dist(by_dist[p.max_tips - 1], palm.center);
    std::erase_if(tips, [&](cv::Point2f t) { return dist(t, palm.center) < cut; });
    tips.resize(std::min<size_t>(tips.size(), p.max_tips));
  }
  return tips;
}

void Fingertips::process(ProcessContext& ctx) {
  const HandSegment* seg = ctx.get<HandSegment>("segment");
  const PalmCircle* palm = ctx.get<PalmCircle>("palm");
  const cv::Mat* depth = ctx.get<cv::Mat>("depth");
  if (depth) check_mat(*depth, CV_16UC1, "input 'depth'");
  if (!seg || !palm) return;
  FingertipSet out;
  out.tips = find_fingertips(*seg, *palm, p_);
  std::vector<cv::Point2f> kept;
  for (const cv::Point2f& t : out.tips) {
    float z = palm->depth_mm;
    bool found = !depth;
    if (depth) {
      // Nearest pixel (growing square rings) that is on the hand and has a depth near the palm's.
      const cv::Point c(cvRound(t.x), cvRound(t.y));
      for (int r = 0; r <= p_.search_px && !found; ++r)
        for (int dy = -r; dy <= r && !found; ++dy)
          for (int dx = -r; dx <= r && !found; ++dx) {
            if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
            const cv::Point q = c + cv::Point(dx, dy);
            if (q.x < 0 || q.y < 0 || q.x >= depth->cols || q.y >= depth->rows) continue;
            const uint16_t d = depth->at<uint16_t>(q);
            if (!d || !seg->mask.at<uint8_t>(q) || std::abs(d - palm->depth_mm) > p_.depth_band_mm)
              continue;
            z = d;
            found = true;
          }
    }
    // A hull point with no reading near the palm's depth lies on something behind the hand that
    // the segmentation band took in, not on a finger.
    if (!found) continue;
    kept.push_back(t);
    out.depth_mm.push_back(z);
  }
  out.tips = std::move(kept);
  ctx.emit("tips", std::move(out));
}

HF_REGISTER_NODE(Fingertips)

}  // namespace hf::lack
