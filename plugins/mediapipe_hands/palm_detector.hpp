// mp_palm_detector: MediaPipe's palm detector (palm_detection_lite/full.tflite on XNNPACK). The
// image is letterboxed to 192x192 (longer side fills it, zero borders), RGB in 0..1; the 2016
// SSD anchors (4 layers, strides 8/16/16/16, fixed anchor size) decode boxes and 7 palm
// keypoints, scores pass a sigmoid and score_threshold, weighted NMS (IoU nms_threshold) merges
// overlaps, and each palm becomes the rotated hand rectangle the landmark model crops
// (palm_detection_detection_to_roi: wrist -> middle finger MCP pointing up, 2.6x the box, shifted
// half a box towards the fingers, square). The model file is checked by sha256 at open
// (scripts/fetch_mediapipe_models.sh fetches it). With `skip` connected (typically
// `hand.landmarks@prev`) no detection runs on frames where it holds landmarks: the landmark node
// is tracking; the output is then empty.
//
// Inputs: image (Mat 8UC3 BGR), skip (optional HandLandmarks)   Outputs: palms (MpPalmDetections)
// Parameters: model, model_dir, threads, score_threshold, nms_threshold, max_palms
//
//   - id: palm
//     type: mp_palm_detector
//     inputs: { image: camera.image, skip: hand.landmarks@prev }
//     params: { model: lite, score_threshold: 0.5 }
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/node.hpp"
#include "plugins/mediapipe_hands/hand_geometry.hpp"
#include "plugins/mediapipe_hands/mp_types.hpp"
#include "plugins/mediapipe_hands/xnn_model.hpp"

namespace handflow::mp {

struct PalmDetectorParams {
  std::string model = "lite";
  std::string model_dir;  // "" = HANDFLOW_MODEL_DIR or ~/.cache/handflow/mediapipe
  int threads = 1;
  double score_threshold = 0.5;
  double nms_threshold = 0.3;
  int max_palms = 1;
};

// The detector without the node: tests and benchmarks use it directly.
class PalmDetector {
 public:
  static constexpr int kInputSize = 192;
  explicit PalmDetector(const PalmDetectorParams& p);
  PalmDetections detect(const cv::Mat& bgr);
  const std::vector<Anchor>& anchors() const { return anchors_; }

 private:
  PalmDetectorParams p_;
  std::unique_ptr<XnnModel> model_;
  std::vector<Anchor> anchors_;
};

class PalmDetectorNode final : public hf::Node {
 public:
  using Params = PalmDetectorParams;
  static hf::NodeSpec spec();
  explicit PalmDetectorNode(const Params& p) : p_(p) {}
  void open(const hf::NodeEnv&) override;
  void process(hf::ProcessContext& ctx) override;

 private:
  Params p_;
  std::unique_ptr<PalmDetector> detector_;
};

}  // namespace handflow::mp
