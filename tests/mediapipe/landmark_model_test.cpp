// End-to-end tests of the XNNPACK runtime on MediaPipe's models with real images (TI1K):
// the landmark lite model, fed a square crop around the labelled hand box, must put its index
// and thumb tip keypoints near the labelled tips; the palm detector must find the hand.
// Input normalisation follows the package's graphs: ImageToTensorCalculator with
// output_tensor_float_range {min: 0 max: 1}, RGB, 224x224 (landmarks) and 192x192 letterboxed
// (palms).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plugins/mediapipe_hands/xnn_model.hpp"
#include "tests/mediapipe/test_support.hpp"

namespace handflow::mp {
namespace {

using testing::Ti1kLabel;

constexpr int kLandmarkSize = 224;
constexpr int kPalmSize = 192;
constexpr int kThumbTip = 4;
constexpr int kIndexTip = 8;

// A square region of the image: centre and side in continuous pixel coordinates (pixel centres
// at +0.5), rotated by `rotation` radians (clockwise on screen, as MediaPipe's rects).
struct Crop {
  cv::Point2f center;
  float side = 0;
  float rotation = 0;

  // Image position of a point given in tensor pixels of a size x size tensor.
  cv::Point2f to_image(float u, float v, int size) const {
    const float c = std::cos(rotation), s = std::sin(rotation), k = side / size;
    const float dx = u * k - 0.5f * side, dy = v * k - 0.5f * side;
    return {center.x + c * dx - s * dy, center.y + s * dx + c * dy};
  }
};

// Writes the crop as an RGB float [0,1] NHWC size x size tensor into dst.
void crop_to_tensor(const cv::Mat& bgr, const Crop& crop, int size, float* dst, int border) {
  const double c = std::cos(crop.rotation), s = std::sin(crop.rotation), k = crop.side / size;
  // Source pixel index of each destination pixel index (WARP_INVERSE_MAP), both at +0.5.
  const cv::Point2f origin = crop.to_image(0.5f, 0.5f, size);
  const cv::Matx23d m(c * k, -s * k, origin.x - 0.5, s * k, c * k, origin.y - 0.5);
  cv::Mat patch, rgb;
  cv::warpAffine(bgr, patch, m, cv::Size(size, size), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 border);
  cv::cvtColor(patch, rgb, cv::COLOR_BGR2RGB);
  cv::Mat tensor(size, size, CV_32FC3, dst);
  rgb.convertTo(tensor, CV_32FC3, 1.0 / 255.0);
}

// The crop MediaPipe derives from a hand's landmarks for the next frame
// (HandLandmarksToRectCalculator + RectTransformationCalculator of the package's graph: hand
// axis from the wrist to the middle of the index/middle/ring knuckles pointing up, bounding box
// of the palm and lower finger joints in that frame, scaled 2x, shifted by -0.1 of its height
// towards the fingers, squared on its long side).
Crop crop_from_landmarks(const std::vector<cv::Point2f>& p) {
  constexpr int kSubset[] = {0, 1, 2, 3, 5, 6, 9, 10, 13, 14, 17, 18};
  const cv::Point2f knuckles = 0.5f * (0.5f * (p[5] + p[13]) + p[9]);
  const float rotation =
      static_cast<float>(M_PI / 2 - std::atan2(-(knuckles.y - p[0].y), knuckles.x - p[0].x));
  const float c = std::cos(rotation), s = std::sin(rotation);
  cv::Point2f lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (int i : kSubset) {  // rotate into the hand's frame
    const cv::Point2f q(c * p[i].x + s * p[i].y, -s * p[i].x + c * p[i].y);
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  }
  const cv::Point2f mid = 0.5f * (lo + hi);
  const float height = hi.y - lo.y;
  Crop crop;
  crop.rotation = rotation;
  crop.center = {c * mid.x - s * mid.y, s * mid.x + c * mid.y};
  crop.center += cv::Point2f(0.1f * height * s, -0.1f * height * c);
  crop.side = 2.0f * std::max(hi.x - lo.x, height);
  return crop;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Ti1kSet {
  std::filesystem::path dir;
  std::vector<Ti1kLabel> labels;
};

Ti1kSet ti1k() {
  Ti1kSet set;
  set.dir = testing::data_dir() / "hands" / "ti1k";
  if (std::filesystem::exists(set.dir / "labels.txt")) {
    set.labels = testing::read_ti1k_labels(set.dir / "labels.txt");
  }
  return set;
}

struct LandmarkErrors {
  std::vector<double> index, thumb, presence;
};

// Runs the landmark model on a crop and returns the 21 keypoints in image pixels.
std::vector<cv::Point2f> landmarks(XnnModel& model, const cv::Mat& image, const Crop& crop) {
  crop_to_tensor(image, crop, kLandmarkSize, model.input().data(), cv::BORDER_REPLICATE);
  model.invoke();
  const auto out = model.output(0);  // 21 x (x, y, z), x and y in tensor pixels
  std::vector<cv::Point2f> points;
  for (int i = 0; i < 21; ++i)
    points.push_back(crop.to_image(out[3 * i], out[3 * i + 1], kLandmarkSize));
  return points;
}

// Runs the landmark model on every TI1K image on an upright square crop of `scale` x the longer
// side of the labelled box around its centre; with `refine`, runs it again on the crop derived
// from those landmarks, as tracking from one frame to the next does.
LandmarkErrors run_landmarks(XnnModel& model, const Ti1kSet& set, float scale, bool refine) {
  LandmarkErrors e;
  for (const Ti1kLabel& l : set.labels) {
    const cv::Mat image = cv::imread((set.dir / "images" / l.name).string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      ADD_FAILURE() << "cannot read " << l.name;
      continue;
    }
    const float w = static_cast<float>(image.cols), h = static_cast<float>(image.rows);
    Crop crop;
    crop.center = {0.5f * (l.x0 + l.x1) * w, 0.5f * (l.y0 + l.y1) * h};
    crop.side = scale * std::max((l.x1 - l.x0) * w, (l.y1 - l.y0) * h);
    std::vector<cv::Point2f> points = landmarks(model, image, crop);
    if (refine) points = landmarks(model, image, crop_from_landmarks(points));
    e.index.push_back(cv::norm(points[kIndexTip] - cv::Point2f(l.index_x * w, l.index_y * h)));
    e.thumb.push_back(cv::norm(points[kThumbTip] - cv::Point2f(l.thumb_x * w, l.thumb_y * h)));
    e.presence.push_back(model.output(1)[0]);
  }
  return e;
}

TEST(LandmarkModel, RunsAndHasTheExpectedInterface) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  auto model = XnnModel::from_file(path, 1);
  EXPECT_EQ(model->input_shape(), (std::vector<int32_t>{1, 224, 224, 3}));
  ASSERT_EQ(model->num_outputs(), 4u);
  std::fill(model->input().begin(), model->input().end(), 0.5f);
  model->invoke();
  for (size_t o = 0; o < 4; ++o) {
    for (float v : model->output(o)) ASSERT_TRUE(std::isfinite(v)) << "output " << o;
  }
  EXPECT_LT(model->output(1)[0], 0.5f) << "hand presence on a grey image";
}

TEST(LandmarkModel, SameResultsWithOneAndTwoThreads) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  auto one = XnnModel::from_file(path, 1);
  auto two = XnnModel::from_file(path, 2);
  for (size_t i = 0; i < one->input().size(); ++i) {
    one->input()[i] = two->input()[i] = static_cast<float>((i * 7919) % 256) / 255.0f;
  }
  one->invoke();
  two->invoke();
  for (size_t o = 0; o < one->num_outputs(); ++o) {
    for (size_t i = 0; i < one->output(o).size(); ++i) {
      EXPECT_NEAR(one->output(o)[i], two->output(o)[i], 1e-3f) << "output " << o << "[" << i << "]";
    }
  }
}

TEST(LandmarkModel, FingertipsOnTi1kNearLabels) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  const Ti1kSet set = ti1k();
  HANDFLOW_REQUIRE_DATA(set.dir);
  ASSERT_EQ(set.labels.size(), 120u) << "labels.txt of " << set.dir;
  auto model = XnnModel::from_file(path, 1);
  constexpr float kScale = 1.5f;  // of the labelled box's longer side
  for (float scale : {1.25f, 1.5f, 1.75f, 2.0f}) {
    for (bool refine : {false, true}) {
      if (refine && scale != kScale) continue;
      const LandmarkErrors e = run_landmarks(*model, set, scale, refine);
      std::printf(
          "[ti1k] crop %.2fx%s: median error index tip %.2f px, thumb tip %.2f px, "
          "median presence %.3f (n=%zu)\n",
          scale, refine ? " + landmark re-crop" : "", median(e.index), median(e.thumb),
          median(e.presence), e.index.size());
      if (scale != kScale) continue;
      // TI1K marks the tips slightly inside the finger; the model's tip sits ~3 px further out.
      const std::string key = refine ? "refined" : "crop";
      RecordProperty("ti1k_index_median_px_" + key, std::to_string(median(e.index)));
      RecordProperty("ti1k_thumb_median_px_" + key, std::to_string(median(e.thumb)));
      EXPECT_LT(median(e.index), 10.0);
      EXPECT_LT(median(e.thumb), 10.0);
      EXPECT_GT(median(e.presence), 0.9);
    }
  }
}

// Generates the 2016 SSD anchors of the palm detector (centres only: fixed_anchor_size), as
// SsdAnchorsCalculator does with the package's options: strides 8/16/16/16, two anchors per
// layer and cell (aspect ratio 1 plus the interpolated scale), layers of one stride merged.
std::vector<cv::Point2f> palm_anchors() {
  const int strides[] = {8, 16, 16, 16};
  std::vector<cv::Point2f> anchors;
  for (size_t layer = 0; layer < 4;) {
    size_t last = layer;
    while (last < 4 && strides[last] == strides[layer]) ++last;
    const int cells = kPalmSize / strides[layer];
    const size_t per_cell = 2 * (last - layer);
    for (int y = 0; y < cells; ++y) {
      for (int x = 0; x < cells; ++x) {
        for (size_t a = 0; a < per_cell; ++a) {
          anchors.emplace_back((x + 0.5f) / cells, (y + 0.5f) / cells);
        }
      }
    }
    layer = last;
  }
  return anchors;
}

TEST(PalmModel, FindsTheHandInTi1kImages) {
  HANDFLOW_REQUIRE_MODEL(path, "palm_detection_lite.tflite");
  const Ti1kSet set = ti1k();
  HANDFLOW_REQUIRE_DATA(set.dir);
  // The data README lists 120 labelled images (an empty labels.txt would run the loop 0 times).
  ASSERT_EQ(set.labels.size(), 120u) << "labels.txt of " << set.dir;
  auto model = XnnModel::from_file(path, 1);
  const auto anchors = palm_anchors();
  ASSERT_EQ(anchors.size(), 2016u);
  int found = 0, confident = 0;
  for (const Ti1kLabel& l : set.labels) {
    const cv::Mat image = cv::imread((set.dir / "images" / l.name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << l.name;
    // Letterbox as the package's graph does: the longer side fills the input, zero borders.
    Crop crop;
    crop.side = static_cast<float>(std::max(image.cols, image.rows));
    crop.center = {0.5f * image.cols, 0.5f * image.rows};
    crop_to_tensor(image, crop, kPalmSize, model->input().data(), cv::BORDER_CONSTANT);
    model->invoke();
    const auto boxes = model->output(0);   // 2016 x 18: cx, cy, w, h, 7 keypoints, in pixels
    const auto logits = model->output(1);  // 2016 scores before the sigmoid
    const size_t best = std::max_element(logits.begin(), logits.end()) - logits.begin();
    const cv::Point2f centre =
        crop.to_image(anchors[best].x * kPalmSize + boxes[18 * best],
                      anchors[best].y * kPalmSize + boxes[18 * best + 1], kPalmSize);
    found += centre.x >= l.x0 * image.cols && centre.x <= l.x1 * image.cols &&
             centre.y >= l.y0 * image.rows && centre.y <= l.y1 * image.rows;
    confident += logits[best] > 0.0f;  // sigmoid > 0.5
  }
  // TI1K shows pointing hands whose palm is often cut by the image border: the detector still
  // localises them but with scores below 0.5 on a good part of them (open palms elsewhere in the
  // shared data score 0.9+).
  std::printf(
      "[ti1k] palm detector: best box centre inside the hand box in %d of %zu images; "
      "best score > 0.5 in %d\n",
      found, set.labels.size(), confident);
  EXPECT_GE(found, static_cast<int>(0.9 * set.labels.size()));
}

}  // namespace
}  // namespace handflow::mp
