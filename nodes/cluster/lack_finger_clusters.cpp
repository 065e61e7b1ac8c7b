#include "nodes/cluster/lack_finger_clusters.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"
#include "nodes/cluster/dbscan.hpp"

namespace hf::lack {

NodeSpec FingerClustering::spec() {
  return SpecBuilder<FingerClustering>("lack_finger_clusters", "cluster")
      .summary(
          "Palm disc cut out, DBSCAN on the finger pixels (grid index), one fingertip per "
          "cluster.")
      .reference("Lack 2014, Sec. 3.4.2, Algorithms 1-3, Fig. 3.11")
      .input<HandSegment>("segment", "the repaired hand mask")
      .input<PalmCircle>("palm", "the palm")
      .input<FingertipSet>("tips", "the fingertips")
      .output<FingerClusters>("clusters", "finger clusters with their tips")
      .param(&Params::eps, "eps", "DBSCAN neighbourhood radius (px)", 0.5, 50)
      .param(&Params::min_pts, "min_pts", "DBSCAN core point: neighbours incl. itself", 1, 500)
      .param(&Params::stride, "stride", "use every stride-th pixel (1 = all)", 1, 8)
      .param(&Params::cut_factor, "cut_factor", "palm disc cut out, in palm radii", 0, 5)
      .param(&Params::min_pixels, "min_pixels", "smaller clusters are dropped", 1, 100000)
      .param(&Params::tip_max_px, "tip_max_px", "a tip is on a cluster within this distance", 0,
             100)
      .parallel()
      .param(&Params::split_merged, "split_merged",
             "a cluster holding several tips is split among them by angle around the palm centre "
             "(false: it keeps its furthest tip)")
      .example(
          "- id: clusters\n  type: lack_finger_clusters\n"
          "  inputs: { segment: morph.segment, palm: palm.palm, tips: tips.tips }\n"
          "  params: { eps: 2.5, min_pts: 4 }")
      .build();
}

void FingerClustering::process(ProcessContext& ctx) {
  const HandSegment* seg = ctx.get<HandSegment>("segment");
  const PalmCircle* palm = ctx.get<PalmCircle>("palm");
  const FingertipSet* tips = ctx.get<FingertipSet>("tips");
  if (!seg || !palm || !tips) return;
  check_mat(seg->mask, CV_8UC1, "input 'segment' mask");
  const cv::Rect roi = mask_roi(*seg);
  const cv::Rect box = cv::boundingRect(seg->mask(roi)) + roi.tl();
  const float cut = palm->radius * static_cast<float>(p_.cut_factor);
  const float cut2 = cut * cut;
  std::vector<cv::Point> pts;
  for (int y = box.y; y < box.y + box.height; y += p_.stride) {
    const uint8_t* m = seg->mask.ptr<uint8_t>(y);
    const float dy = y - palm->center.y;
    for (int x = box.x; x < box.x + box.width; x += p_.stride) {
      const float dx = x - palm->center.x;
      if (m[x] && dx * dx + dy * dy > cut2) pts.emplace_back(x, y);
    }
  }
  // The pixels lie on a lattice: the index-image query gives dbscan()'s labels, 5-10x faster.
  const std::vector<int> label = dbscan_lattice(pts, p_.stride, p_.eps * p_.stride, p_.min_pts);
  int n = 0;
  for (int l : label) n = std::max(n, l + 1);
  std::vector<std::vector<cv::Point>> members(n);
  FingerClusters out;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (label[i] == kNoise)
      ++out.noise_points;
    else
      members[label[i]].push_back(pts[i]);
  }
  // Each tip goes to the cluster with the nearest member.
  std::vector<std::vector<int>> tips_of(n);
  const float max2 =
      static_cast<float>(p_.tip_max_px * p_.tip_max_px) + static_cast<float>(p_.stride * p_.stride);
  const auto palm_dist = [&](cv::Point2f t) { return cv::norm(t - palm->center); };
  for (size_t t = 0; t < tips->tips.size(); ++t) {
    const cv::Point2f tip = tips->tips[t];
    int best = -1;
    float best_d = max2;
    for (int c = 0; c < n; ++c)
      for (const cv::Point& q : members[c]) {
        const float d = (q.x - tip.x) * (q.x - tip.x) + (q.y - tip.y) * (q.y - tip.y);
        if (d <= best_d) best_d = d, best = c;
      }
    if (best >= 0) tips_of[best].push_back(static_cast<int>(t));
  }
  // Fingers pressed together form one cluster with several tips: with `split_merged` its pixels
  // are shared out by their angle around the palm centre (fingers are radial) to the nearest
  // tip's; otherwise the cluster keeps its furthest tip.
  const auto angle = [&](cv::Point2f q) {
    return std::atan2(q.y - palm->center.y, q.x - palm->center.x);
  };
  std::vector<std::vector<cv::Point>> part_of_tip(tips->tips.size());
  for (int c = 0; c < n; ++c) {
    const std::vector<int>& ts = tips_of[c];
    if (ts.empty()) continue;
    if (ts.size() == 1 || !p_.split_merged) {
      int keep = ts[0];
      for (int t : ts)
        if (palm_dist(tips->tips[t]) > palm_dist(tips->tips[keep])) keep = t;
      part_of_tip[keep] = std::move(members[c]);
      continue;
    }
    std::vector<double> ta;
    for (int t : ts) ta.push_back(angle(tips->tips[t]));
    for (const cv::Point& q : members[c]) {
      const double a = angle(cv::Point2f(q));
      size_t best = 0;
      double bd = 1e9;
      for (size_t i = 0; i < ts.size(); ++i) {
        double d = std::abs(a - ta[i]);
        if (d > CV_PI) d = 2 * CV_PI - d;
        if (d < bd) bd = d, best = i;
      }
      part_of_tip[ts[best]].push_back(q);
    }
  }
  // In tip order, so the output follows the hull like the tips.
  for (size_t t = 0; t < tips->tips.size(); ++t) {
    std::vector<cv::Point>& pts_t = part_of_tip[t];
    if (pts_t.empty()) continue;
    if (static_cast<int>(pts_t.size()) * p_.stride * p_.stride < p_.min_pixels) continue;
    out.clusters.push_back({std::move(pts_t), tips->tips[t], tips->depth_mm[t]});
  }
  ctx.emit("clusters", std::move(out));
}

HF_REGISTER_NODE(FingerClustering)

}  // namespace hf::lack
