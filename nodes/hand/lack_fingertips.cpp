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
      .optional_input<cv::Mat>("depth", "16UC1 depth in mm", {"16UC1"})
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
      .param(&Params::continuity_mm, "continuity_mm",
             "where a reading just outside the mask is within this of its neighbour inside, the "
             "depth band cut a continuing surface (the forearm): hull points within "
             "cut_margin_px of such a stretch are no tips (0 = off)",
             0, 1000)
      .param(&Params::split_dip_factor, "split_dip_factor",
             "hull neighbours within merge_px / merge_deg are still two tips when the contour "
             "between them dips deeper than this many palm radii (the valley between two "
             "fingers; 0 = the thesis' rule alone)",
             0, 5)
      .param(&Params::max_width_factor, "max_width_factor",
             "a hull point where the hand is wider than this many palm radii, "
             "width_probe_factor radii behind it towards the palm, is no tip (0 = off)",
             0, 10)
      .param(&Params::width_probe_factor, "width_probe_factor",
             "where the width test looks behind a hull point (palm radii)", 0, 5)
      .param(&Params::max_tips, "max_tips", "keep at most this many (furthest from the palm)", 1,
             20)
      .parallel()
      .example(
          "- id: tips\n  type: lack_fingertips\n"
          "  inputs: { segment: morph.segment, palm: palm.palm, depth: camera.depth }")
      .build();
}

int band_cut_pixels(const cv::Mat& mask, const cv::Mat& depth, cv::Point at, int radius,
                    float band_from_mm, float band_mm, double continuity_mm) {
  const cv::Rect frame(0, 0, mask.cols, mask.rows);
  int cut = 0;
  for (int y = at.y - radius; y <= at.y + radius; ++y)
    for (int x = at.x - radius; x <= at.x + radius; ++x) {
      if ((x - at.x) * (x - at.x) + (y - at.y) * (y - at.y) > radius * radius ||
          !frame.contains({x, y}) || mask.at<uint8_t>(y, x))
        continue;
      const uint16_t d = depth.at<uint16_t>(y, x);
      // Outside the band (in it, the mask ended for another reason: a cut between two fingers).
      if (!d || std::abs(d - band_from_mm) < band_mm) continue;
      bool continues = false;
      for (int ny = -1; ny <= 1 && !continues; ++ny)
        for (int nx = -1; nx <= 1 && !continues; ++nx) {
          const cv::Point n(x + nx, y + ny);
          if (!frame.contains(n) || !mask.at<uint8_t>(n)) continue;
          const uint16_t dn = depth.at<uint16_t>(n);
          continues = dn && std::abs(d - dn) <= continuity_mm;
        }
      cut += continues;
    }
  return cut;
}

double contour_dip(const std::vector<cv::Point>& contour, int from, int to, int dir) {
  const int n = static_cast<int>(contour.size());
  if (n == 0) return 0;
  const cv::Point2f a = contour[from], b = contour[to];
  const cv::Point2f ab = b - a;
  const float len = std::hypot(ab.x, ab.y);
  double dip = 0;
  for (int k = from, steps = 0; k != to && steps < n; k = (k + dir + n) % n, ++steps) {
    const cv::Point2f q = cv::Point2f(contour[k]) - a;
    const double d = len > 0 ? std::abs(ab.x * q.y - ab.y * q.x) / len : std::hypot(q.x, q.y);
    dip = std::max(dip, d);
  }
  return dip;
}

double width_behind(const cv::Mat& mask, cv::Point2f tip, const PalmCircle& palm,
                    double probe_factor) {
  cv::Point2f u = palm.center - tip;
  const float len = std::hypot(u.x, u.y);
  if (len <= 0) return 0;
  u *= 1.0f / len;
  const cv::Point2f b = tip + u * static_cast<float>(probe_factor * palm.radius);
  // Behind a tip close to the palm (a bent thumb's) the probe lands on the palm, which is wide
  // for every finger: no width to judge there (the forearm's end lies far out).
  if (std::hypot(b.x - palm.center.x, b.y - palm.center.y) < palm.radius) return 0;
  const cv::Point2f v(-u.y, u.x);
  const cv::Rect frame(0, 0, mask.cols, mask.rows);
  const auto on = [&](cv::Point2f q) {
    const cv::Point r(cvRound(q.x), cvRound(q.y));
    return frame.contains(r) && mask.at<uint8_t>(r);
  };
  if (!on(b)) return 0;
  const int reach = static_cast<int>(std::ceil(4 * palm.radius));
  double width = 1;
  for (int side : {-1, 1})
    for (int k = 1; k <= reach && on(b + v * static_cast<float>(side * k)); ++k) width += 1;
  return width;
}

std::vector<cv::Point2f> find_fingertips(const HandSegment& seg, const PalmCircle& palm,
                                         const FingertipsParams& p, const cv::Mat* depth) {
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
  const float band = seg.band_mm > 0 ? seg.band_mm : static_cast<float>(p.depth_band_mm);
  // Candidates: far enough from the palm, not on the segmentation disc's cut, the depth band's cut
  // or the image edge.
  std::vector<cv::Point2f> cand;
  std::vector<int> cand_index;  // into the contour
  for (int i : hull) {
    const cv::Point2f q = c[i];
    if (dist(q, palm.center) < p.min_tip_factor * palm.radius) continue;
    if (seg.radius_px > 0 && dist(q, seg.seed) > seg.radius_px - p.cut_margin_px) continue;
    if (q.x < 1 || q.y < 1 || q.x > seg.mask.cols - 2 || q.y > seg.mask.rows - 2) continue;
    // Three: one stray pixel at a real tip is no cut; a cut's corner has a few within reach.
    if (depth && p.continuity_mm > 0 &&
        band_cut_pixels(seg.mask, *depth, c[i], cvRound(p.cut_margin_px), seg.depth_mm, band,
                        p.continuity_mm) >= 3)
      continue;
    if (p.max_width_factor > 0 &&
        width_behind(seg.mask, q, palm, p.width_probe_factor) > p.max_width_factor * palm.radius)
      continue;
    cand.push_back(q);
    cand_index.push_back(i);
  }
  if (cand.empty()) return {};
  // The hull's direction along the contour, so that the arc between two hull points is known.
  int dir = 1;
  if (hull.size() >= 3) {
    int up = 0;
    const int n = static_cast<int>(c.size());
    for (size_t k = 0; k < hull.size(); ++k)
      up += ((hull[(k + 1) % hull.size()] - hull[k] + n) % n) < n / 2 ? 1 : -1;
    dir = up >= 0 ? 1 : -1;
  }
  const auto valley = [&](size_t a, size_t b) {
    return contour_dip(c, cand_index[a], cand_index[b], dir);
  };
  // Consecutive hull points i, j (candidates) are one tip by the thesis' 20 px / 10 degree rule,
  // unless the contour between them dips deeper than split_dip_factor palm radii (the valley
  // between two fingers; hull points on one rounded tip are joined by a nearly straight arc).
  const auto same_tip = [&](size_t i, size_t j) {
    const cv::Point2f a = cand[i], b = cand[j];
    double d = std::abs(ang(a) - ang(b)) * 180 / CV_PI;
    d = std::min(d, 360 - d);
    if (!(dist(a, b) < p.merge_px && d < p.merge_deg)) return false;
    return p.split_dip_factor <= 0 || valley(i, j) <= p.split_dip_factor * palm.radius;
  };
  // Groups of consecutive hull points; the hull is closed, so the last group may join the first.
  std::vector<std::vector<cv::Point2f>> groups{{cand[0]}};
  for (size_t i = 1; i < cand.size(); ++i) {
    if (same_tip(i - 1, i))
      groups.back().push_back(cand[i]);
    else
      groups.push_back({cand[i]});
  }
  if (groups.size() > 1 && same_tip(cand.size() - 1, 0)) {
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
  if (depth) check_same_size(*depth, "input 'depth'", seg->mask, "input 'segment' mask");
  FingertipSet out;
  out.tips = find_fingertips(*seg, *palm, p_, depth);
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
