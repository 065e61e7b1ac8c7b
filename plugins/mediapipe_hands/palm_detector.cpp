#include "plugins/mediapipe_hands/palm_detector.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/mat.hpp"
#include "nodes/types/hand_types.hpp"
#include "plugins/mediapipe_hands/model_files.hpp"

namespace handflow::mp {

PalmDetector::PalmDetector(const PalmDetectorParams& p)
    : p_(p),
      model_(load_verified_model(p.model_dir, "palm_detection_" + p.model + ".tflite", p.threads)),
      anchors_(ssd_anchors()) {
  if (model_->input_shape() != std::vector<int32_t>{1, kInputSize, kInputSize, 3} ||
      model_->num_outputs() != 2 || model_->output(0).size() != anchors_.size() * 18 ||
      model_->output(1).size() != anchors_.size())
    throw std::runtime_error("palm_detection_" + p.model +
                             ".tflite: unexpected tensor shapes (expected input 1x192x192x3, "
                             "outputs 2016x18 and 2016)");
}

PalmDetections PalmDetector::detect(const cv::Mat& bgr) {
  const HandRect lb = letterbox_rect(bgr.size());
  rect_to_tensor(bgr, lb, kInputSize, model_->input().data(), cv::BORDER_CONSTANT);
  model_->invoke();
  DecodeOptions d;
  d.min_score = static_cast<float>(p_.score_threshold);
  d.scale = kInputSize;
  std::vector<Detection> dets =
      decode_detections(model_->output(0).data(), model_->output(1).data(), anchors_, d);
  dets = weighted_nms(std::move(dets), static_cast<float>(p_.nms_threshold), p_.max_palms);
  PalmDetections out;
  out.image_size = bgr.size();
  for (const Detection& det : dets) {
    const Detection img = detection_to_image(det, lb, kInputSize);
    PalmDetection pd;
    pd.box = img.box;
    pd.keypoints = img.keypoints;
    pd.score = img.score;
    pd.rect = palm_to_hand_rect(img);
    out.palms.push_back(pd);
  }
  return out;
}

hf::NodeSpec PalmDetectorNode::spec() {
  return hf::SpecBuilder<PalmDetectorNode>("mp_palm_detector", "mediapipe")
      .summary(
          "MediaPipe palm detector on XNNPACK: letterbox 192x192, 2016 SSD anchors, weighted "
          "NMS, rotated hand rectangles for mp_hand_landmarks.")
      .reference("MediaPipe Hands 0.4.1675469240 (palm_detection_cpu graph)")
      .input<cv::Mat>("image", "8-bit BGR image (8UC3)")
      .optional_input<hf::HandLandmarks>(
          "skip", "when it holds landmarks (e.g. hand.landmarks@prev), no detection this frame")
      .output<PalmDetections>("palms", "hand rectangles, best score first (empty when skipped)")
      .choice(&Params::model, "model", "palm_detection_<model>.tflite", {"lite", "full"})
      .path(&Params::model_dir, "model_dir",
            "model folder (\"\" = HANDFLOW_MODEL_DIR or ~/.cache/handflow/mediapipe)",
            hf::PathRole::input)
      .param(&Params::threads, "threads", "XNNPACK threads (1 = the calling thread)", 1, 64)
      .param(&Params::score_threshold, "score_threshold", "minimum palm score after the sigmoid",
             0.0, 1.0)
      .param(&Params::nms_threshold, "nms_threshold", "IoU above which boxes merge (weighted NMS)",
             0.0, 1.0)
      .param(&Params::max_palms, "max_palms", "at most this many palms (best first)", 1, 20)
      .example(
          "plugins: [../build/plugins/mediapipe_hands.so]\nnodes:\n  - id: palm\n    type: "
          "mp_palm_detector\n    inputs: { image: camera.image, skip: hand.landmarks@prev }")
      .build();
}

void PalmDetectorNode::open(const hf::NodeEnv&) {
  try {
    if (!detector_) detector_ = std::make_unique<PalmDetector>(p_);
  } catch (const std::exception& e) {
    throw hf::RuntimeError(std::string("mp_palm_detector: ") + e.what());
  }
}

void PalmDetectorNode::process(hf::ProcessContext& ctx) {
  if (ctx.get<hf::HandLandmarks>("skip")) return ctx.emit_empty("palms");
  const cv::Mat& img = hf::require_mat(ctx, "image", CV_8UC3);
  ctx.emit("palms", detector_->detect(img));
}

}  // namespace handflow::mp
