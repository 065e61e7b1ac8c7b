// tip_tracker: the fingertip carried through the frames its detector gets wrong (002_..., Sec.
// II-F/III-D: a swipe is "a continuous displacement of the index fingertip across successive
// frames", so one frame on the wrong blob breaks it). Detection by a contour chain fails in
// bursts on video: a hand moving slowly leaves too little in a motion mask (no fingertip), a
// knuckle or a background edge merged into the blob becomes the farthest hull vertex for a few
// frames (a jump). This node follows the last good fingertip through the image by pyramidal
// Lucas-Kanade (cv::calcOpticalFlowPyrLK, window win_px, max_level pyramid levels), checked
// forward-backward (the point tracked back must land within lk_check_px of where it started),
// and per frame:
//   - a detection within gate_px of the tracked point (or the first one, or one after the track
//     was lost) is the fingertip, as detected: the track is confirmed;
//   - otherwise (no detection, or one that jumped away), the tracked point is the fingertip for
//     up to max_coast frames in a row (confidence coast_confidence); a detection that stays away
//     longer than that is a new hand and restarts the track there;
//   - a tracked point that fails the check, or leaves the image, ends the track (no fingertip
//     until the next detection).
// A reset clears the track.
//
// Inputs: image (Mat 8UC3 BGR or 8UC1, the frame the detection came from), tip (Fingertip,
//   optional: the detection)
// Outputs: tip (Fingertip)
// Parameters: gate_px, max_coast, win_px, max_level, lk_check_px, coast_confidence
//
//   - id: tracked
//     type: tip_tracker
//     inputs: { image: camera.image, tip: tip_raw.tip }
//     params: { gate_px: 40, max_coast: 10 }
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/node.hpp"

namespace hf::nodes {

struct TipTrackerParams {
  double gate_px = 40;
  int max_coast = 10;
  int confirm = 3;
  int win_px = 21;
  int max_level = 3;
  double lk_check_px = 2;
  double coast_confidence = 0.5;
};

class TipTracker final : public Node {
 public:
  using Params = TipTrackerParams;
  static NodeSpec spec();
  explicit TipTracker(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override {
    prev_.clear();
    away_.clear();
    tracking_ = false;
    coasted_ = 0;
  }

 private:
  Params p_;
  std::vector<cv::Mat> prev_;  // the previous frame's grey pyramid
  bool tracking_ = false;
  cv::Point2f point_;              // the fingertip on the previous frame
  int coasted_ = 0;                // frames in a row given by the tracker alone
  std::vector<cv::Point2f> away_;  // consecutive detections away from the track, near each other
  int finger_ = 1;
};

}  // namespace hf::nodes
