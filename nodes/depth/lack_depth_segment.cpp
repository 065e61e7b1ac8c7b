#include "nodes/depth/lack_depth_segment.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"

namespace hf::lack {

NodeSpec DepthSegment::spec() {
  return SpecBuilder<DepthSegment>("lack_depth_segment", "depth")
      .summary(
          "Depth segmentation around the palm seed (55 px, 10 cm) with flood-fill hole "
          "repair.")
      .reference("Lack 2014, Sec. 3.2, Fig. 3.6; Sec. 3.6.3 (negative flood-fill mask)")
      .input<cv::Mat>("depth", "16UC1 depth in mm, 0 = no reading", {"16UC1"})
      .input<HandSeed>("seed", "a point inside the hand (previous palm centre)")
      .output<HandSegment>("segment", "8UC1 hand mask (255 = hand) and its disc")
      .param(&Params::radius_px, "radius_px", "x/y distance from the seed, at most", 1, 2000)
      .param(&Params::depth_band_mm, "depth_band_mm", "depth difference to the seed, at most", 1,
             2000)
      .param(&Params::fill_holes, "fill_holes", "fill the hand's outer contours (hole repair)")
      .parallel()
      .example(
          "- id: segment\n  type: lack_depth_segment\n"
          "  inputs: { depth: camera.depth, seed: locate.seed }\n"
          "  params: { radius_px: 55, depth_band_mm: 100 }")
      .build();
}

void DepthSegment::process(ProcessContext& ctx) {
  const cv::Mat& depth = require_mat(ctx, "depth", CV_16UC1);
  const HandSeed* seed = ctx.get<HandSeed>("seed");
  if (!seed) return;
  const double r = p_.radius_px, r2 = r * r;
  const cv::Rect roi = cv::Rect(cvFloor(seed->point.x - r), cvFloor(seed->point.y - r),
                                cvCeil(2 * r) + 1, cvCeil(2 * r) + 1) &
                       cv::Rect(0, 0, depth.cols, depth.rows);
  if (roi.empty()) return;
  cv::Mat raw(roi.size(), CV_8UC1, cv::Scalar(0));
  // Cp(z) of this frame: the seed's depth is the previous palm's, and a hand moving towards the
  // camera would otherwise pull the body behind it into the band.
  double z0 = seed->depth_mm;
  {
    std::vector<uint16_t> near;
    const cv::Point c(cvRound(seed->point.x), cvRound(seed->point.y));
    for (int y = std::max(0, c.y - 5); y <= std::min(depth.rows - 1, c.y + 5); ++y)
      for (int x = std::max(0, c.x - 5); x <= std::min(depth.cols - 1, c.x + 5); ++x) {
        const uint16_t d = depth.at<uint16_t>(y, x);
        if (d && std::abs(d - seed->depth_mm) < p_.depth_band_mm) near.push_back(d);
      }
    if (!near.empty()) {
      std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
      z0 = near[near.size() / 2];
    }
  }
  for (int y = 0; y < roi.height; ++y) {
    const uint16_t* d = depth.ptr<uint16_t>(roi.y + y) + roi.x;
    uint8_t* m = raw.ptr<uint8_t>(y);
    const double dy = roi.y + y - seed->point.y;
    for (int x = 0; x < roi.width; ++x) {
      const double dx = roi.x + x - seed->point.x;
      if (d[x] && std::abs(d[x] - z0) < p_.depth_band_mm && dx * dx + dy * dy < r2) m[x] = 255;
    }
  }
  // The seed must lie on the hand; otherwise the flood fill would select the background.
  cv::Point s(cvRound(seed->point.x) - roi.x, cvRound(seed->point.y) - roi.y);
  if (!s.inside(cv::Rect(0, 0, roi.width, roi.height)) || !raw.at<uint8_t>(s)) {
    cv::Mat nz;
    cv::findNonZero(raw, nz);
    if (nz.empty()) return;
    double best = 1e18;
    for (int i = 0; i < nz.rows; ++i) {
      const cv::Point q = nz.at<cv::Point>(i);
      const double d2 = (q - s).dot(q - s);
      if (d2 < best) best = d2, s = q;
    }
  }
  cv::floodFill(raw, s, cv::Scalar(128), nullptr, cv::Scalar(0), cv::Scalar(0), 8);
  cv::Mat hand = raw == 128;
  if (p_.fill_holes) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(hand.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(hand, contours, -1, cv::Scalar(255), cv::FILLED);
  }
  HandSegment out;
  out.mask = pool_.zeros(depth.size(), roi);
  hand.copyTo(out.mask(roi));
  out.roi = roi;
  out.seed = seed->point;
  out.radius_px = static_cast<float>(r);
  out.depth_mm = static_cast<float>(z0);
  out.band_mm = static_cast<float>(p_.depth_band_mm);
  ctx.emit("segment", std::move(out));
}

HF_REGISTER_NODE(DepthSegment)

}  // namespace hf::lack
