#include "nodes/fingertip/motion_mask.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

namespace {

// |grad| of a grey image in grey levels per pixel (the 3x3 Sobel of a ramp of slope s is 8 s).
cv::Mat gradient_magnitude(const cv::Mat& grey) {
  cv::Mat gx, gy, mag;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::magnitude(gx, gy, mag);
  return mag;
}

}  // namespace

NodeSpec MotionMask::spec() {
  return SpecBuilder<MotionMask>("motion_mask", "fingertip")
      .summary(
          "Where the image changed: |grey(t) - grey(t - frame_gap)| > diff_thr, dilated; for "
          "picking the moving hand out of a skin-coloured background.")
      .reference("frame differencing")
      .input<cv::Mat>("image", "8UC3 BGR or 8UC1 image", {"8UC3", "8UC1"})
      .output<cv::Mat>("mask", "8UC1 motion mask (255 = moving)", {"8UC1"})
      .param(&Params::frame_gap, "frame_gap", "frames between the two compared", 1, 100)
      .param(&Params::diff_thr, "diff_thr", "grey difference that counts as motion", 0, 255)
      .param(&Params::blur_px, "blur_px", "Gaussian blur of the grey frames (odd; <= 1 = none)", 0,
             51)
      .param(&Params::open_px, "open_px", "opening of the moving pixels (<= 1 = none)", 0, 51)
      .param(&Params::dilate_px, "dilate_px", "dilation of the moving pixels (0 = none)", 0, 201)
      .param(&Params::compensate, "compensate",
             "warp the older frame by the camera's own motion (tracked corners, homography)")
      .param(&Params::match_gain, "match_gain",
             "scale the older frame to the current one's mean brightness (automatic exposure)")
      .param(&Params::edge_tolerance_px, "edge_tolerance_px",
             "misregistration (px) tolerated at still edges: the threshold rises by this times "
             "the smaller grey gradient (per px) of the two frames (0 = off)",
             0.0, 50.0)
      .example(
          "- id: motion\n  type: motion_mask\n  inputs: { image: camera.image }\n"
          "  params: { frame_gap: 3, diff_thr: 15, dilate_px: 25, compensate: true }")
      .build();
}

void MotionMask::process(ProcessContext& ctx) {
  const cv::Mat& image = require_mat(ctx, "image");
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected an 8UC3 BGR or 8UC1 image, got " +
                       describe_mat(image));
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image.clone();
  if (p_.blur_px > 1) {
    const int k = p_.blur_px | 1;
    cv::GaussianBlur(grey, grey, {k, k}, 0);
  }
  if (!history_.empty() && history_.back().size() != grey.size()) history_.clear();
  cv::Mat mask = cv::Mat::zeros(grey.size(), CV_8UC1);
  if (static_cast<int>(history_.size()) >= p_.frame_gap) {
    const cv::Mat& old = history_.front();
    cv::Mat warped = old;
    if (p_.compensate) {
      std::vector<cv::Point2f> p0, p1;
      cv::goodFeaturesToTrack(old, p0, 300, 0.01, 10);
      if (p0.size() > 20) {
        std::vector<uchar> status;
        std::vector<float> err;
        cv::calcOpticalFlowPyrLK(old, grey, p0, p1, status, err);
        std::vector<cv::Point2f> a, b;
        for (size_t i = 0; i < p0.size(); ++i)
          if (status[i]) a.push_back(p0[i]), b.push_back(p1[i]);
        if (a.size() >= 10) {
          const cv::Mat H = cv::findHomography(a, b, cv::RANSAC, 3.0);
          if (!H.empty())
            cv::warpPerspective(old, warped, H, grey.size(), cv::INTER_LINEAR,
                                cv::BORDER_REPLICATE);
        }
      }
    }
    if (p_.match_gain) {
      // An automatic exposure changes the whole frame's brightness: scale the older frame to the
      // current one's mean first.
      // (Into a new image: without a warp, `warped` is the stored frame itself.)
      const double m_old = cv::mean(warped)[0], m_new = cv::mean(grey)[0];
      if (m_old > 1) {
        cv::Mat scaled;
        warped.convertTo(scaled, CV_8U, m_new / m_old);
        warped = scaled;
      }
    }
    cv::Mat diff;
    cv::absdiff(grey, warped, diff);
    if (p_.edge_tolerance_px > 0) {
      // Misregistered by d px, a background edge of gradient g differs by about d * g: raise the
      // threshold there by edge_tolerance_px * g. g is the smaller of the two frames' gradients:
      // a still edge is in both frames at the same place, while the edge of something that moved
      // is strong in one frame only and keeps the plain threshold.
      cv::Mat g;
      cv::min(gradient_magnitude(grey), gradient_magnitude(warped), g);
      cv::Mat d;
      diff.convertTo(d, CV_32F);
      mask = d > p_.diff_thr + p_.edge_tolerance_px * g;
    } else {
      mask = diff > p_.diff_thr;
    }
    if (p_.open_px > 1)
      cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                       cv::getStructuringElement(cv::MORPH_ELLIPSE, {p_.open_px, p_.open_px}));
    if (p_.dilate_px > 1)
      cv::dilate(mask, mask,
                 cv::getStructuringElement(cv::MORPH_ELLIPSE, {p_.dilate_px, p_.dilate_px}));
  }
  history_.push_back(grey);
  while (static_cast<int>(history_.size()) > p_.frame_gap) history_.pop_front();
  ctx.emit("mask", mask);
}

HF_REGISTER_NODE(MotionMask)

}  // namespace hf::nodes
