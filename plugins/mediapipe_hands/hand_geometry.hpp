// The geometry of MediaPipe's hand pipeline, free of any model or node so it can be tested alone:
// rotated square crops (image <-> tensor mapping, warpAffine into a float tensor), the palm
// detector's SSD anchors (SsdAnchorsCalculator), box and keypoint decoding
// (TensorsToDetectionsCalculator), weighted non-maximum suppression (NonMaxSuppressionCalculator,
// WEIGHTED), the hand rectangle from a palm detection (palm_detection_detection_to_roi: rotation
// from keypoint 0 to 2, target 90 deg, scale 2.6, shift_y -0.5, square long side) and from the
// landmarks of the previous frame (hand_landmarks_to_rect: landmarks 0,1,2,3,5,6,9,10,13,14,17,18,
// scale 2.0, shift_y -0.1). Everything here is in image pixels unless said otherwise.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

namespace handflow::mp {

// A rotated rectangle in image pixels: centre, size, rotation in radians (clockwise on screen,
// as MediaPipe's NormalizedRect.rotation).
struct HandRect {
  cv::Point2f center;
  float width = 0, height = 0;
  float rotation = 0;

  // Image position of a point given in pixels of a size_w x size_h tensor spanning the rect.
  cv::Point2f to_image(float u, float v, int size_w, int size_h) const;
  // The four corners (top-left, top-right, bottom-right, bottom-left in the rect's frame).
  std::array<cv::Point2f, 4> corners() const;
  bool contains(cv::Point2f p) const;
};

// Writes the rect's content as an RGB float [0,1] NHWC size x size tensor into dst (bgr: 8UC3).
void rect_to_tensor(const cv::Mat& bgr, const HandRect& rect, int size, float* dst,
                    int border_mode);

// The letterbox of an image into a square tensor: the longer side fills it, centred.
HandRect letterbox_rect(cv::Size image);

struct SsdAnchorOptions {
  int num_layers = 4;
  float min_scale = 0.1484375f;
  float max_scale = 0.75f;
  int input_width = 192, input_height = 192;
  float anchor_offset_x = 0.5f, anchor_offset_y = 0.5f;
  std::vector<int> strides = {8, 16, 16, 16};
  std::vector<float> aspect_ratios = {1.0f};
  float interpolated_scale_aspect_ratio = 1.0f;
  bool fixed_anchor_size = true;
};

// Anchor: centre and size, normalised to the input (0..1).
struct Anchor {
  float x = 0, y = 0, w = 1, h = 1;
};
std::vector<Anchor> ssd_anchors(const SsdAnchorOptions& o = {});

// A palm detection in normalised input (tensor) coordinates, 0..1.
struct Detection {
  cv::Rect2f box;                          // x, y = top-left
  std::array<cv::Point2f, 7> keypoints{};  // 0 wrist, 2 middle finger MCP, ...
  float score = 0;
};

struct DecodeOptions {
  int num_coords = 18;
  int num_keypoints = 7;
  float scale = 192;  // x/y/w/h scale of the raw values (the input size)
  float score_clip = 100;
  float min_score = 0.5f;  // after the sigmoid
};
// Decodes raw boxes (anchors.size() x num_coords) and score logits; keeps scores >= min_score.
std::vector<Detection> decode_detections(const float* boxes, const float* logits,
                                         const std::vector<Anchor>& anchors,
                                         const DecodeOptions& o = {});

float iou(const cv::Rect2f& a, const cv::Rect2f& b);
// Weighted NMS: the best remaining detection and every other one overlapping it by IoU > threshold
// form a cluster; its box and keypoints are the score-weighted mean, its score the best one's.
// Result sorted by score, at most max_detections (<= 0: all).
std::vector<Detection> weighted_nms(std::vector<Detection> dets, float iou_threshold,
                                    int max_detections = -1);

// A detection (normalised within `letterbox`) in image pixels.
Detection detection_to_image(const Detection& d, const HandRect& letterbox, int tensor_size);

// RectTransformationCalculator: shift (in units of the rect's size, in its rotated frame), square
// on the long side, scale.
HandRect transform_rect(HandRect r, float scale, float shift_x, float shift_y, bool square_long);

// The hand crop of a palm detection in image pixels (palm_detection_detection_to_roi).
HandRect palm_to_hand_rect(const Detection& image_detection);
// The hand rectangle of a palm box seen with the given rotation (palm_to_hand_rect's rule: 2.6x
// the box, shifted half a box towards the fingers, square); palm_to_hand_rect takes the rotation
// from keypoints 0 -> 2, mp_hand_landmarks' try_flipped the same turned by 180 degrees.
HandRect palm_box_to_hand_rect(const cv::Rect2f& box, float rotation);

// The next frame's crop from 21 landmarks in image pixels (hand_landmarks_to_rect + transform).
HandRect landmarks_to_hand_rect(const std::array<cv::Point2f, 21>& points);

// A fingertip moved to another label convention (mp_index_fingertip's tip_along/tip_across): `tip`
// plus `along` x (tip - dip) plus `across` x (tip - dip) turned 90 deg, clockwise on screen (image
// y down) when `clockwise` (MediaPipe handedness < 0.5), counter-clockwise otherwise, so a
// mirrored hand gets the mirrored point. A degenerate segment (|tip - dip| <= 1e-6 px) returns
// `tip`.
cv::Point2f adapt_tip(cv::Point2f dip, cv::Point2f tip, bool clockwise, double along,
                      double across);

}  // namespace handflow::mp
