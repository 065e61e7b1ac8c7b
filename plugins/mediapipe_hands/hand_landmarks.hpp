// mp_hand_landmarks: MediaPipe's hand landmark model (hand_landmark_lite/full.tflite on XNNPACK)
// for one hand. The crop is a rotated square: the best palm of `palms` when that input holds one,
// else the rectangle tracked from this node's previous landmarks (hand_landmarks_to_rect:
// landmarks 0,1,2,3,5,6,9,10,13,14,17,18 in the frame of the wrist -> middle knuckles axis, 2x,
// shifted 0.1 towards the fingers, square). The crop is warped to 224x224 (RGB 0..1, border
// replicated); the 21 keypoints are mapped back to image pixels (z scaled like x). Below
// presence_threshold the hand is lost: no output, tracking stops, and a detector whose `skip` is
// fed `landmarks@prev` runs again on the next frame. With `tracking: false` only palms are used
// (still images). `refine` re-runs the model that many times on the crop derived from its own
// landmarks (what tracking does on the next frame of a video, applied within one frame: for
// still images, whose palm crop is coarser than a landmark crop). The model file is checked by
// sha256 at open.
// When a palm crop's presence is below the threshold, further crops are tried, in this order,
// until one holds a hand: with `try_flipped` the same palm turned by 180 degrees (the palm model
// often takes a pointing fist seen from behind for a hand pointing the other way: the rectangle is
// then shifted to the wrong side of the palm box and the landmark model sees no hand), then the
// next palms of `palms` up to `palm_candidates`. Each try costs one model run; the defaults
// (1 candidate, no flip) are MediaPipe's own behaviour.
//
// Inputs: image (Mat 8UC3 BGR), palms (optional MpPalmDetections)
// max_hands (still images, default 1): with more, every palm of `palms` (best first) whose
// centre is not inside an already found hand's landmarks gets its own landmark run (and refine
// passes, and its flipped try), up to max_hands hands; `hands` lists them, `landmarks` and `rect`
// are the first. With 1, `hands` holds the one hand of `landmarks`.
//
// Outputs: landmarks (HandLandmarks), rect (MpHandRect: the crop used), hands (HandLandmarksList)
// Parameters: model, model_dir, threads, presence_threshold, tracking, refine, palm_candidates,
//   try_flipped, max_hands
//
//   - id: hand
//     type: mp_hand_landmarks
//     inputs: { image: camera.image, palms: palm.palms }
//     params: { model: lite, presence_threshold: 0.5 }
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/node.hpp"
#include "nodes/types/hand_types.hpp"
#include "plugins/mediapipe_hands/hand_geometry.hpp"
#include "plugins/mediapipe_hands/mp_types.hpp"
#include "plugins/mediapipe_hands/xnn_model.hpp"

namespace handflow::mp {

struct HandLandmarksParams {
  std::string model = "lite";
  std::string model_dir;
  int threads = 1;
  double presence_threshold = 0.5;
  bool tracking = true;
  int refine = 0;
  int palm_candidates = 1;
  bool try_flipped = false;
  int max_hands = 1;
};

// The landmark model without the node.
class LandmarkModel {
 public:
  static constexpr int kInputSize = 224;
  LandmarkModel(const std::string& model, const std::string& dir, int threads);
  // Runs on the crop `rect` of bgr; points in image pixels.
  hf::HandLandmarks run(const cv::Mat& bgr, const HandRect& rect);

 private:
  std::unique_ptr<XnnModel> model_;
  std::string name_;
};

class HandLandmarksNode final : public hf::Node {
 public:
  using Params = HandLandmarksParams;
  static hf::NodeSpec spec();
  explicit HandLandmarksNode(const Params& p) : p_(p) {}
  void open(const hf::NodeEnv&) override;
  void process(hf::ProcessContext& ctx) override;
  void reset() override { track_.reset(); }

 private:
  // max_hands > 1: one landmark run (and its refine passes) per palm not inside a found hand.
  void process_many(hf::ProcessContext& ctx, const cv::Mat& img, const PalmDetections& palms);
  Params p_;
  std::unique_ptr<LandmarkModel> model_;
  std::optional<HandRect> track_;
};

}  // namespace handflow::mp
