#include "nodes/fingertip/tip_tracker.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec TipTracker::spec() {
  return SpecBuilder<TipTracker>("tip_tracker", "fingertip")
      .summary(
          "Fingertip detection bridged by Lucas-Kanade tracking through missed or jumped frames.")
      .reference("002_... (ESP32 first-person system), Sec. II-F, III-D")
      .input<cv::Mat>("image", "8UC3 BGR or 8UC1 frame the detection came from", {"8UC3", "8UC1"})
      .optional_input<Fingertip>("tip", "the detected fingertip; empty = none this frame")
      .output<Fingertip>("tip", "the fingertip: detected, or tracked (lower confidence)")
      .param(&Params::gate_px, "gate_px",
             "a detection this close to the tracked point confirms the track (px)", 0, 10000)
      .param(&Params::max_coast, "max_coast",
             "frames in a row the tracked point may stand in for a missing or jumped detection", 0,
             1000)
      .param(&Params::confirm, "confirm",
             "detections in a row away from the track (and within gate_px of each other) that "
             "restart it there",
             1, 1000)
      .param(&Params::win_px, "win_px", "Lucas-Kanade window side (px)", 5, 101)
      .param(&Params::max_level, "max_level", "Lucas-Kanade pyramid levels above the image", 0, 8)
      .param(&Params::lk_check_px, "lk_check_px",
             "forward-backward check: the point tracked back must land this close (px)", 0, 100)
      .param(&Params::coast_confidence, "coast_confidence",
             "confidence of a fingertip given by the tracker alone", 0, 1)
      .example(
          "- id: tracked\n  type: tip_tracker\n"
          "  inputs: { image: camera.image, tip: tip_raw.tip }\n"
          "  params: { gate_px: 40, max_coast: 10 }")
      .build();
}

void TipTracker::process(ProcessContext& ctx) {
  const cv::Mat& image = require_mat(ctx, "image");
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected an 8UC3 BGR or 8UC1 image, got " +
                       describe_mat(image));
  const auto* detected = ctx.get<Fingertip>("tip");
  if (!tracking_ && !detected) {  // nothing to follow, nor to start from: no pyramid needed
    prev_.clear();
    return;
  }
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  const cv::Size win(p_.win_px, p_.win_px);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(grey, pyramid, win, p_.max_level);

  // Where the previous fingertip went (forward-backward checked).
  bool tracked = false;
  cv::Point2f moved;
  if (tracking_ && !prev_.empty() && prev_[0].size() == pyramid[0].size()) {
    std::vector<cv::Point2f> from{point_}, to, back;
    std::vector<uchar> ok, ok_back;
    std::vector<float> err;
    const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    cv::calcOpticalFlowPyrLK(prev_, pyramid, from, to, ok, err, win, p_.max_level, term);
    if (ok[0]) {
      cv::calcOpticalFlowPyrLK(pyramid, prev_, to, back, ok_back, err, win, p_.max_level, term);
      const cv::Rect2f inside(0, 0, static_cast<float>(grey.cols), static_cast<float>(grey.rows));
      tracked =
          ok_back[0] && cv::norm(back[0] - point_) <= p_.lk_check_px && inside.contains(to[0]);
      moved = to[0];
    }
  }
  prev_ = std::move(pyramid);

  const auto emit = [&](cv::Point2f at, float confidence) {
    point_ = at;
    tracking_ = true;
    ctx.emit("tip", Fingertip{at, confidence, finger_});
  };
  if (detected) {
    const bool confirms = tracked && cv::norm(detected->point - moved) <= p_.gate_px;
    if (!confirms && tracked) {
      if (!away_.empty() && cv::norm(detected->point - away_.back()) > p_.gate_px) away_.clear();
      away_.push_back(detected->point);
    }
    if (confirms || !tracked || coasted_ >= p_.max_coast ||
        static_cast<int>(away_.size()) >= p_.confirm) {
      coasted_ = 0;  // confirmed, or a track (re)started at the detection
      away_.clear();
      finger_ = detected->finger;
      return emit(detected->point, detected->confidence);
    }
  } else {
    away_.clear();
    if (!tracked || coasted_ >= p_.max_coast) {
      tracking_ = false;  // nothing to go on: the track ends
      coasted_ = 0;
      return;
    }
  }
  ++coasted_;  // the detection is missing or jumped away: the tracked point stands in
  emit(moved, static_cast<float>(p_.coast_confidence));
}

HF_REGISTER_NODE(TipTracker)

}  // namespace hf::nodes
