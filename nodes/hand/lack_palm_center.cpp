#include "nodes/hand/lack_palm_center.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"

namespace hf::lack {

NodeSpec PalmCenter::spec() {
  return SpecBuilder<PalmCenter>("lack_palm_center", "hand")
      .summary(
          "Palm centre and radius: distance transform, 25x25 Gaussian, the candidate nearest "
          "the wrist; palm depth.")
      .reference("Lack 2014, Sec. 3.3 (Figs. 3.8, 3.9), Sec. 3.5.1, Sec. 3.6.3")
      .input<HandSegment>("segment", "the repaired hand mask")
      .optional_input<cv::Mat>("depth", "16UC1 depth in mm, for the palm depth", {"16UC1"})
      .output<PalmCircle>("palm", "centre, radius and depth of the palm; empty = undefined")
      .param(&Params::blur_px, "blur_px", "Gaussian kernel size (odd)", 1, 99)
      .param(&Params::candidate_ratio, "candidate_ratio",
             "local maxima at least this fraction of the highest compete", 0.1, 1)
      .param(&Params::wrist_dir_deg, "wrist_dir_deg",
             "image direction of the wrist (90 = down) for choosing a candidate", -360, 360)
      .param(&Params::refine_px, "refine_px",
             "move to the raw distance maximum within this many px (0 = the smoothed peak)", 0, 100)
      .param(&Params::radius_scale, "radius_scale", "palm radius over the inscribed radius", 0.5, 3)
      .param(&Params::min_radius_px, "min_radius_px", "smaller palms are no hand", 0, 500)
      .param(&Params::max_fill, "max_fill",
             "mask over disc area above which the mask is negative (undefined status)", 0.1, 1)
      .parallel()
      .example(
          "- id: palm\n  type: lack_palm_center\n"
          "  inputs: { segment: morph.segment, depth: camera.depth }")
      .build();
}

void PalmCenter::process(ProcessContext& ctx) {
  const HandSegment* seg = ctx.get<HandSegment>("segment");
  if (!seg) return;
  check_mat(seg->mask, CV_8UC1, "input 'segment' mask");
  const cv::Rect area = mask_roi(*seg);
  const cv::Rect box = cv::boundingRect(seg->mask(area)) + area.tl();
  if (box.area() == 0) return;
  const double disc = CV_PI * seg->radius_px * seg->radius_px;
  if (cv::countNonZero(seg->mask(box)) > p_.max_fill * disc) return;
  // A one-pixel border of background so the distance transform sees the ROI edge as outside.
  cv::Mat roi;
  cv::copyMakeBorder(seg->mask(box), roi, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat dt, smooth;
  cv::distanceTransform(roi, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const int k = p_.blur_px | 1;
  cv::GaussianBlur(dt, smooth, cv::Size(k, k), 0);
  double best = 0;
  cv::minMaxLoc(smooth, nullptr, &best);
  if (best <= 0) return;
  cv::Mat dil;
  cv::dilate(smooth, dil, cv::Mat());
  const cv::Point2f wrist(static_cast<float>(std::cos(p_.wrist_dir_deg * CV_PI / 180)),
                          static_cast<float>(std::sin(p_.wrist_dir_deg * CV_PI / 180)));
  cv::Point pick(-1, -1);
  float pick_score = -1e9f;
  for (int y = 0; y < smooth.rows; ++y)
    for (int x = 0; x < smooth.cols; ++x) {
      const float v = smooth.at<float>(y, x);
      if (v < p_.candidate_ratio * best || v < dil.at<float>(y, x)) continue;
      const float score = wrist.x * x + wrist.y * y;
      if (score > pick_score) pick_score = score, pick = {x, y};
    }
  if (pick.x < 0) return;
  // The smoothed peak is pulled towards the wide forearm; the raw maximum near it is the centre
  // of the largest inscribed circle, where the palm is.
  if (p_.refine_px > 0) {
    const cv::Rect win = cv::Rect(pick.x - p_.refine_px, pick.y - p_.refine_px,
                                  2 * p_.refine_px + 1, 2 * p_.refine_px + 1) &
                         cv::Rect(0, 0, dt.cols, dt.rows);
    cv::Point at;
    cv::minMaxLoc(dt(win), nullptr, nullptr, nullptr, &at);
    pick = at + win.tl();
  }
  const float inscribed = dt.at<float>(pick);
  if (inscribed < p_.min_radius_px) return;
  PalmCircle palm;
  palm.center =
      cv::Point2f(static_cast<float>(pick.x + box.x - 1), static_cast<float>(pick.y + box.y - 1));
  palm.radius = static_cast<float>(inscribed * p_.radius_scale);
  const cv::Rect image(0, 0, seg->mask.cols, seg->mask.rows);
  if (!image.contains(cv::Point(cvRound(palm.center.x), cvRound(palm.center.y)))) return;
  palm.depth_mm = seg->depth_mm;
  if (const cv::Mat* depth = ctx.get<cv::Mat>("depth")) {
    check_mat(*depth, CV_16UC1, "input 'depth'");
    check_same_size(*depth, "input 'depth'", seg->mask, "input 'segment' mask");
    const int h = std::max(1, cvRound(inscribed / 2));
    std::vector<uint16_t> vals;
    const cv::Point c(cvRound(palm.center.x), cvRound(palm.center.y));
    for (int y = std::max(0, c.y - h); y <= std::min(depth->rows - 1, c.y + h); ++y)
      for (int x = std::max(0, c.x - h); x <= std::min(depth->cols - 1, c.x + h); ++x) {
        const uint16_t d = depth->at<uint16_t>(y, x);
        if (d && seg->mask.at<uint8_t>(y, x)) vals.push_back(d);
      }
    if (!vals.empty()) {
      std::nth_element(vals.begin(), vals.begin() + vals.size() / 2, vals.end());
      palm.depth_mm = vals[vals.size() / 2];
    }
  }
  ctx.emit("palm", palm);
}

HF_REGISTER_NODE(PalmCenter)

}  // namespace hf::lack
