#include "plugins/mediapipe_hands/hand_landmarks.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/mat.hpp"
#include "plugins/mediapipe_hands/model_files.hpp"
#include "plugins/mediapipe_hands/mp_types.hpp"

namespace handflow::mp {

LandmarkModel::LandmarkModel(const std::string& model, const std::string& dir, int threads)
    : model_(load_verified_model(dir, "hand_landmark_" + model + ".tflite", threads)),
      name_("hand_landmark_" + model + ".tflite") {
  if (model_->input_shape() != std::vector<int32_t>{1, kInputSize, kInputSize, 3} ||
      model_->num_outputs() != 4 || model_->output(0).size() != 63 ||
      model_->output(1).size() != 1 || model_->output(2).size() != 1)
    throw std::runtime_error(name_ +
                             ": unexpected tensor shapes (expected input 1x224x224x3, outputs "
                             "63 landmarks, presence, handedness, world landmarks)");
}

hf::HandLandmarks LandmarkModel::run(const cv::Mat& bgr, const HandRect& rect) {
  rect_to_tensor(bgr, rect, kInputSize, model_->input().data(), cv::BORDER_REPLICATE);
  model_->invoke();
  const auto pts = model_->output(0);  // 21 x (x, y, z) in tensor pixels
  hf::HandLandmarks h;
  const float z_scale = rect.width / kInputSize;
  for (int i = 0; i < 21; ++i) {
    const cv::Point2f p = rect.to_image(pts[3 * i], pts[3 * i + 1], kInputSize, kInputSize);
    h.points[i] = {p.x, p.y, pts[3 * i + 2] * z_scale};
  }
  h.presence = model_->output(1)[0];
  h.handedness = model_->output(2)[0];
  return h;
}

hf::NodeSpec HandLandmarksNode::spec() {
  return hf::SpecBuilder<HandLandmarksNode>("mp_hand_landmarks", "mediapipe")
      .summary(
          "MediaPipe hand landmark model on XNNPACK: 21 keypoints in image pixels from a "
          "palm rectangle or the crop tracked from the previous frame; presence, handedness.")
      .reference("MediaPipe Hands 0.4.1675469240 (hand_landmark_cpu, hand_landmarks_to_rect)")
      .input<cv::Mat>("image", "8-bit BGR image (8UC3)")
      .optional_input<PalmDetections>("palms", "palm detections; the best one is cropped")
      .output<hf::HandLandmarks>("landmarks", "21 keypoints (empty when no hand)")
      .output<HandRect>("rect", "the crop the model ran on (empty when none)")
      .output<hf::HandLandmarksList>(
          "hands", "every hand found (max_hands > 1: one per distinct palm; empty when none)")
      .choice(&Params::model, "model", "hand_landmark_<model>.tflite", {"lite", "full"})
      .path(&Params::model_dir, "model_dir",
            "model folder (\"\" = HANDFLOW_MODEL_DIR or ~/.cache/handflow/mediapipe)",
            hf::PathRole::input)
      .param(&Params::threads, "threads", "XNNPACK threads (1 = the calling thread)", 1, 64)
      .param(&Params::presence_threshold, "presence_threshold",
             "below this hand presence the hand is lost (re-detection)", 0.0, 1.0)
      .param(&Params::tracking, "tracking",
             "crop from the previous frame's landmarks when no palm arrives")
      .param(&Params::refine, "refine",
             "extra passes on the crop derived from this frame's own landmarks", 0, 3)
      .param(&Params::palm_candidates, "palm_candidates",
             "palms tried (best first) until one holds a hand (1 = MediaPipe: the best only)", 1,
             20)
      .param(&Params::try_flipped, "try_flipped",
             "when a palm crop holds no hand, also try that palm turned by 180 degrees")
      .param(&Params::max_hands, "max_hands",
             "still images (tracking: false): up to this many hands, one per palm not inside a "
             "hand found already (1 = MediaPipe's single hand)",
             1, 16)
      .example(
          "plugins: [../build/plugins/mediapipe_hands.so]\nnodes:\n  - id: hand\n    type: "
          "mp_hand_landmarks\n    inputs: { image: camera.image, palms: palm.palms }")
      .build();
}

void HandLandmarksNode::open(const hf::NodeEnv&) {
  try {
    if (!model_) model_ = std::make_unique<LandmarkModel>(p_.model, p_.model_dir, p_.threads);
  } catch (const std::exception& e) {
    throw hf::RuntimeError(std::string("mp_hand_landmarks: ") + e.what());
  }
}

namespace {

// The palm's hand rectangle with the palm's orientation turned by 180 degrees.
HandRect flipped_palm_rect(const PalmDetection& palm) {
  float rotation = palm.rect.rotation + static_cast<float>(CV_PI);
  if (rotation > static_cast<float>(CV_PI)) rotation -= static_cast<float>(2 * CV_PI);
  return palm_box_to_hand_rect(palm.box, rotation);
}

bool usable(const HandRect& r) {
  return r.width > 1 && r.height > 1;
}

}  // namespace

namespace {

std::array<cv::Point2f, 21> points2d(const hf::HandLandmarks& l) {
  std::array<cv::Point2f, 21> pts;
  for (int i = 0; i < 21; ++i) pts[i] = {l.points[i].x, l.points[i].y};
  return pts;
}

// The landmarks' bounding box: a palm whose centre lies in it is that hand again.
cv::Rect2f landmark_box(const hf::HandLandmarks& h) {
  const auto pts = points2d(h);
  return cv::boundingRect(std::vector<cv::Point2f>(pts.begin(), pts.end()));
}

}  // namespace

void HandLandmarksNode::process_many(hf::ProcessContext& ctx, const cv::Mat& img,
                                     const PalmDetections& palms) {
  hf::HandLandmarksList found;
  std::optional<HandRect> first_crop;
  for (const PalmDetection& palm : palms.palms) {
    if (static_cast<int>(found.hands.size()) >= p_.max_hands) break;
    const cv::Point2f c = palm.rect.center;
    if (std::any_of(found.hands.begin(), found.hands.end(),
                    [&](const hf::HandLandmarks& h) { return landmark_box(h).contains(c); }))
      continue;
    std::vector<HandRect> crops{palm.rect};
    if (p_.try_flipped) crops.push_back(flipped_palm_rect(palm));
    for (const HandRect& crop : crops) {
      if (!usable(crop)) continue;
      HandRect used = crop;
      hf::HandLandmarks h = model_->run(img, crop);
      for (int pass = 0; pass < p_.refine && h.presence >= p_.presence_threshold; ++pass) {
        used = landmarks_to_hand_rect(points2d(h));
        h = model_->run(img, used);
      }
      if (h.presence < p_.presence_threshold) continue;
      if (!first_crop) first_crop = used;
      found.hands.push_back(std::move(h));
      break;
    }
  }
  if (found.hands.empty()) return;
  ctx.emit("rect", *first_crop);
  ctx.emit("landmarks", found.hands.front());
  ctx.emit("hands", std::move(found));
}

void HandLandmarksNode::process(hf::ProcessContext& ctx) {
  const cv::Mat& img = hf::require_mat(ctx, "image", CV_8UC3);
  if (const auto* palms = ctx.get<PalmDetections>("palms"); p_.max_hands > 1 && palms) {
    process_many(ctx, img, *palms);
    return;
  }
  std::vector<HandRect> crops;  // in the order they are tried
  if (const auto* palms = ctx.get<PalmDetections>("palms"); palms && !palms->palms.empty()) {
    const size_t n = std::min(palms->palms.size(), static_cast<size_t>(p_.palm_candidates));
    for (size_t i = 0; i < n; ++i) {
      crops.push_back(palms->palms[i].rect);
      if (p_.try_flipped) crops.push_back(flipped_palm_rect(palms->palms[i]));
    }
  } else if (p_.tracking && track_) {
    crops.push_back(*track_);
  }
  track_.reset();
  std::optional<HandRect> crop;
  hf::HandLandmarks h;
  for (const HandRect& c : crops) {
    if (!usable(c)) continue;
    crop = c;
    h = model_->run(img, c);
    if (h.presence >= p_.presence_threshold) break;
  }
  if (!crop) return;
  for (int pass = 0; pass < p_.refine && h.presence >= p_.presence_threshold; ++pass) {
    crop = landmarks_to_hand_rect(points2d(h));
    h = model_->run(img, *crop);
  }
  ctx.emit("rect", *crop);
  if (h.presence < p_.presence_threshold) return;  // lost: the detector runs next frame
  if (p_.tracking) track_ = landmarks_to_hand_rect(points2d(h));
  ctx.emit("hands", hf::HandLandmarksList{{h}});
  ctx.emit("landmarks", std::move(h));
}

}  // namespace handflow::mp
