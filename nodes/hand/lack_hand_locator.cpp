#include "nodes/hand/lack_hand_locator.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/param_rules.hpp"
#include "core/registry.hpp"

namespace hf::lack {

NodeSpec HandLocate::spec() {
  return SpecBuilder<HandLocate>("lack_hand_locate", "hand")
      .summary(
          "Hand locating: the previous palm centre when tracking holds, else the nearest "
          "hand-sized connected depth region in the working volume.")
      .reference("Lack 2014, Sec. 3.2 (replaces the OpenNI hand tracker), Sec. 3.6.3")
      .input<cv::Mat>("depth", "16UC1 depth in mm, 0 = no reading", {"16UC1"})
      .optional_input<PalmCircle>("palm", "the previous frame's palm (connect with @prev)")
      .output<HandSeed>("seed", "a point inside the hand and its depth; empty = no hand")
      .param(&Params::min_depth_mm, "min_depth_mm", "near end of the working volume", 0, 10000)
      .param(&Params::max_depth_mm, "max_depth_mm", "far end of the working volume", 0, 10000)
      .param(&Params::band_mm, "band_mm", "depth extent of one region behind its nearest point", 10,
             1000)
      .param(&Params::focal_px, "focal_px", "focal length (for sizes in mm)", 1, 10000)
      .param(&Params::min_area_mm2, "min_area_mm2", "smallest hand region", 0, 1e7)
      .param(&Params::max_area_mm2, "max_area_mm2", "largest hand region (hand + forearm)", 0, 1e7)
      .param(&Params::min_palm_mm, "min_palm_mm", "smallest inscribed palm radius", 0, 500)
      .param(&Params::max_palm_mm, "max_palm_mm", "largest inscribed palm radius", 0, 500)
      .param(&Params::min_area_ratio, "min_area_ratio",
             "region area over the palm disc area, at least (fingers and wrist)", 0, 100)
      .param(&Params::jump_mm, "jump_mm", "depth step that separates the hand from behind it", 1,
             5000)
      .param(&Params::min_detached, "min_detached",
             "fraction of the region's outline with such a step, at least (not a plane)", 0, 1)
      .param(&Params::whole, "whole", "the region must not touch the left, top or right image edge")
      .param(&Params::step, "step", "search on every step-th pixel", 1, 16)
      .parallel()
      .example(
          "- id: locate\n  type: lack_hand_locate\n"
          "  inputs: { depth: camera.depth, palm: palm.palm@prev }")
      .check([](const Params& p) {
        return rules::not_above("min_depth_mm", p.min_depth_mm, "max_depth_mm", p.max_depth_mm);
      })
      .check([](const Params& p) {
        return rules::not_above("min_area_mm2", p.min_area_mm2, "max_area_mm2", p.max_area_mm2);
      })
      .check([](const Params& p) {
        return rules::not_above("min_palm_mm", p.min_palm_mm, "max_palm_mm", p.max_palm_mm);
      })
      .build();
}

namespace {

// The fraction of the region's outline (image edges excluded) where the depth jumps by more than
// `jump_mm` or has no reading: an object held in front of the scene, not a patch of a plane.
double detached_fraction(const cv::Mat& small, const cv::Mat& region, double jump_mm) {
  int outline = 0, detached = 0;
  for (int y = 1; y + 1 < small.rows; ++y)
    for (int x = 1; x + 1 < small.cols; ++x) {
      if (!region.at<uint8_t>(y, x)) continue;
      const double d = small.at<uint16_t>(y, x);
      bool edge = false, jump = false;
      static const cv::Point kSteps[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const cv::Point o : kSteps) {
        if (region.at<uint8_t>(y + o.y, x + o.x)) continue;
        edge = true;
        const uint16_t n = small.at<uint16_t>(y + o.y, x + o.x);
        if (n == 0 || n > d + jump_mm) jump = true;
      }
      outline += edge;
      detached += edge && jump;
    }
  return outline ? static_cast<double>(detached) / outline : 0;
}

}  // namespace

bool locate_hand(const cv::Mat& depth, const HandLocateParams& p, HandSeed& out) {
  check_mat(depth, CV_16UC1, "depth");
  const int s = std::max(1, p.step);
  cv::Mat small(depth.rows / s, depth.cols / s, CV_16UC1);
  for (int y = 0; y < small.rows; ++y)
    for (int x = 0; x < small.cols; ++x) {
      const uint16_t d = depth.at<uint16_t>(y * s, x * s);
      small.at<uint16_t>(y, x) = (d >= p.min_depth_mm && d <= p.max_depth_mm) ? d : 0;
    }
  // Regions are tried from the nearest: a rejected one (a ball, the body) is removed and the
  // next nearest depth starts the next band.
  for (int attempt = 0; attempt < 4; ++attempt) {
    double nearest = 1e9;
    for (int y = 0; y < small.rows; ++y)
      for (int x = 0; x < small.cols; ++x) {
        const uint16_t d = small.at<uint16_t>(y, x);
        if (d) nearest = std::min<double>(nearest, d);
      }
    if (nearest >= 1e9) return false;
    cv::Mat band = (small > 0) & (small < nearest + p.band_mm);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(band, labels, stats, centroids, 8, CV_32S);
    for (int c = 1; c < n; ++c) {
      const cv::Rect box(stats.at<int>(c, cv::CC_STAT_LEFT), stats.at<int>(c, cv::CC_STAT_TOP),
                         stats.at<int>(c, cv::CC_STAT_WIDTH), stats.at<int>(c, cv::CC_STAT_HEIGHT));
      // The arm may leave the image at the bottom; a hand cut by the other edges is not whole.
      if (p.whole && (box.x == 0 || box.y == 0 || box.br().x >= small.cols)) continue;
      cv::Mat region = labels == c;
      const double z = cv::mean(small, region)[0];
      const double mm_per_px = s * z / p.focal_px;
      const double area = stats.at<int>(c, cv::CC_STAT_AREA) * mm_per_px * mm_per_px;
      if (area < p.min_area_mm2 || area > p.max_area_mm2) continue;
      cv::Mat dt;
      cv::distanceTransform(region, dt, cv::DIST_L2, 3);
      double dt_max = 0;
      cv::Point at;
      cv::minMaxLoc(dt, nullptr, &dt_max, nullptr, &at);
      const double palm = dt_max * mm_per_px;
      if (palm < p.min_palm_mm || palm > p.max_palm_mm) continue;
      if (area < p.min_area_ratio * CV_PI * palm * palm) continue;
      if (detached_fraction(small, region, p.jump_mm) < p.min_detached) continue;
      out.point = cv::Point2f(static_cast<float>(at.x * s), static_cast<float>(at.y * s));
      out.depth_mm = small.at<uint16_t>(at);
      out.tracked = false;
      return true;
    }
    small.setTo(0, band);
  }
  return false;
}

void HandLocate::process(ProcessContext& ctx) {
  const cv::Mat& depth = require_mat(ctx, "depth", CV_16UC1);
  if (const PalmCircle* palm = ctx.get<PalmCircle>("palm")) {
    const cv::Point c(cvRound(palm->center.x), cvRound(palm->center.y));
    if (c.inside(cv::Rect(0, 0, depth.cols, depth.rows)) && palm->depth_mm > 0) {
      ctx.emit("seed", HandSeed{palm->center, palm->depth_mm, true});
      return;
    }
  }
  HandSeed seed;
  if (locate_hand(depth, p_, seed)) ctx.emit("seed", seed);
}

HF_REGISTER_NODE(HandLocate)

}  // namespace hf::lack
