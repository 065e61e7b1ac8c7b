#include "plugins/mediapipe_hands/hand_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace handflow::mp {
namespace {

float normalize_radians(float a) {
  constexpr float kPi = std::numbers::pi_v<float>;
  return a - 2 * kPi * std::floor((a + kPi) / (2 * kPi));
}

// Rotation that turns the vector p0 -> p1 to point at target_deg (90 = up on screen).
float rotation_from(cv::Point2f p0, cv::Point2f p1, float target_deg) {
  const float target = target_deg * std::numbers::pi_v<float> / 180.0f;
  return normalize_radians(target - std::atan2(-(p1.y - p0.y), p1.x - p0.x));
}

float anchor_scale(float min_scale, float max_scale, int index, int count) {
  if (count == 1) return 0.5f * (min_scale + max_scale);
  return min_scale + (max_scale - min_scale) * index / (count - 1.0f);
}

}  // namespace

cv::Point2f HandRect::to_image(float u, float v, int size_w, int size_h) const {
  const float c = std::cos(rotation), s = std::sin(rotation);
  const float dx = u * width / size_w - 0.5f * width, dy = v * height / size_h - 0.5f * height;
  return {center.x + c * dx - s * dy, center.y + s * dx + c * dy};
}

std::array<cv::Point2f, 4> HandRect::corners() const {
  return {to_image(0, 0, 1, 1), to_image(1, 0, 1, 1), to_image(1, 1, 1, 1), to_image(0, 1, 1, 1)};
}

bool HandRect::contains(cv::Point2f p) const {
  const float c = std::cos(rotation), s = std::sin(rotation);
  const cv::Point2f d = p - center;
  const float u = c * d.x + s * d.y, v = -s * d.x + c * d.y;
  return std::abs(u) <= 0.5f * width && std::abs(v) <= 0.5f * height;
}

void rect_to_tensor(const cv::Mat& bgr, const HandRect& rect, int size, float* dst,
                    int border_mode) {
  const double c = std::cos(rect.rotation), s = std::sin(rect.rotation);
  const double kx = rect.width / size, ky = rect.height / size;
  // Source position of destination pixel index (i, j), pixel centres at +0.5 (WARP_INVERSE_MAP).
  const cv::Point2f origin = rect.to_image(0.5f, 0.5f, size, size);
  const cv::Matx23d m(c * kx, -s * ky, origin.x - 0.5, s * kx, c * ky, origin.y - 0.5);
  cv::Mat patch, rgb;
  cv::warpAffine(bgr, patch, m, cv::Size(size, size), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 border_mode);
  cv::cvtColor(patch, rgb, cv::COLOR_BGR2RGB);
  cv::Mat tensor(size, size, CV_32FC3, dst);
  rgb.convertTo(tensor, CV_32FC3, 1.0 / 255.0);
}

HandRect letterbox_rect(cv::Size image) {
  HandRect r;
  r.width = r.height = static_cast<float>(std::max(image.width, image.height));
  r.center = {0.5f * image.width, 0.5f * image.height};
  return r;
}

std::vector<Anchor> ssd_anchors(const SsdAnchorOptions& o) {
  std::vector<Anchor> anchors;
  const int n = static_cast<int>(o.strides.size());
  int layer = 0;
  while (layer < o.num_layers && layer < n) {
    std::vector<float> widths, heights;
    int last = layer;
    while (last < n && o.strides[last] == o.strides[layer]) {
      const float scale = anchor_scale(o.min_scale, o.max_scale, last, n);
      for (float ar : o.aspect_ratios) {
        widths.push_back(scale * std::sqrt(ar));
        heights.push_back(scale / std::sqrt(ar));
      }
      if (o.interpolated_scale_aspect_ratio > 0) {
        const float next =
            last == n - 1 ? 1.0f : anchor_scale(o.min_scale, o.max_scale, last + 1, n);
        const float s = std::sqrt(scale * next), ar = o.interpolated_scale_aspect_ratio;
        widths.push_back(s * std::sqrt(ar));
        heights.push_back(s / std::sqrt(ar));
      }
      ++last;
    }
    const int stride = o.strides[layer];
    const int fh = static_cast<int>(std::ceil(static_cast<float>(o.input_height) / stride));
    const int fw = static_cast<int>(std::ceil(static_cast<float>(o.input_width) / stride));
    for (int y = 0; y < fh; ++y)
      for (int x = 0; x < fw; ++x)
        for (size_t a = 0; a < widths.size(); ++a) {
          Anchor an;
          an.x = (x + o.anchor_offset_x) / fw;
          an.y = (y + o.anchor_offset_y) / fh;
          if (!o.fixed_anchor_size) an.w = widths[a], an.h = heights[a];
          anchors.push_back(an);
        }
    layer = last;
  }
  return anchors;
}

std::vector<Detection> decode_detections(const float* boxes, const float* logits,
                                         const std::vector<Anchor>& anchors,
                                         const DecodeOptions& o) {
  std::vector<Detection> out;
  for (size_t i = 0; i < anchors.size(); ++i) {
    const float logit = std::clamp(logits[i], -o.score_clip, o.score_clip);
    const float score = 1.0f / (1.0f + std::exp(-logit));
    if (score < o.min_score) continue;
    const float* r = boxes + i * o.num_coords;
    const Anchor& a = anchors[i];
    const float cx = r[0] / o.scale * a.w + a.x, cy = r[1] / o.scale * a.h + a.y;
    const float w = r[2] / o.scale * a.w, h = r[3] / o.scale * a.h;
    if (!(w > 0 && h > 0)) continue;  // degenerate or NaN box
    Detection d;
    d.box = {cx - 0.5f * w, cy - 0.5f * h, w, h};
    for (int k = 0; k < o.num_keypoints && k < 7; ++k)
      d.keypoints[k] = {r[4 + 2 * k] / o.scale * a.w + a.x, r[5 + 2 * k] / o.scale * a.h + a.y};
    d.score = score;
    out.push_back(d);
  }
  return out;
}

float iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float inter = (a & b).area();
  const float uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0f;
}

std::vector<Detection> weighted_nms(std::vector<Detection> dets, float iou_threshold,
                                    int max_detections) {
  std::stable_sort(dets.begin(), dets.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> out;
  std::vector<bool> used(dets.size(), false);
  for (size_t i = 0; i < dets.size(); ++i) {
    if (used[i]) continue;
    if (max_detections > 0 && static_cast<int>(out.size()) >= max_detections) break;
    float total = 0;
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    std::array<cv::Point2f, 7> kp{};
    for (size_t j = i; j < dets.size(); ++j) {
      if (used[j] || (j != i && iou(dets[i].box, dets[j].box) <= iou_threshold)) continue;
      used[j] = true;
      const Detection& d = dets[j];
      const float w = d.score;
      total += w;
      x0 += w * d.box.x, y0 += w * d.box.y;
      x1 += w * (d.box.x + d.box.width), y1 += w * (d.box.y + d.box.height);
      for (size_t k = 0; k < kp.size(); ++k) kp[k] += w * d.keypoints[k];
    }
    Detection m;
    m.score = dets[i].score;
    m.box = {x0 / total, y0 / total, (x1 - x0) / total, (y1 - y0) / total};
    for (size_t k = 0; k < kp.size(); ++k) m.keypoints[k] = kp[k] / total;
    out.push_back(m);
  }
  return out;
}

Detection detection_to_image(const Detection& d, const HandRect& lb, int tensor_size) {
  const float n = static_cast<float>(tensor_size);
  Detection r = d;
  // The letterbox is axis-aligned; map the corners.
  const cv::Point2f tl = lb.to_image(d.box.x * n, d.box.y * n, tensor_size, tensor_size);
  const cv::Point2f br = lb.to_image((d.box.x + d.box.width) * n, (d.box.y + d.box.height) * n,
                                     tensor_size, tensor_size);
  r.box = {tl.x, tl.y, br.x - tl.x, br.y - tl.y};
  for (size_t k = 0; k < r.keypoints.size(); ++k)
    r.keypoints[k] =
        lb.to_image(d.keypoints[k].x * n, d.keypoints[k].y * n, tensor_size, tensor_size);
  return r;
}

HandRect transform_rect(HandRect r, float scale, float shift_x, float shift_y, bool square_long) {
  const float c = std::cos(r.rotation), s = std::sin(r.rotation);
  r.center.x += r.width * shift_x * c - r.height * shift_y * s;
  r.center.y += r.width * shift_x * s + r.height * shift_y * c;
  if (square_long) r.width = r.height = std::max(r.width, r.height);
  r.width *= scale;
  r.height *= scale;
  return r;
}

HandRect palm_box_to_hand_rect(const cv::Rect2f& box, float rotation) {
  HandRect r;
  r.center = {box.x + 0.5f * box.width, box.y + 0.5f * box.height};
  r.width = box.width;
  r.height = box.height;
  r.rotation = rotation;
  return transform_rect(r, 2.6f, 0.0f, -0.5f, true);
}

HandRect palm_to_hand_rect(const Detection& d) {
  return palm_box_to_hand_rect(d.box, rotation_from(d.keypoints[0], d.keypoints[2], 90.0f));
}

HandRect landmarks_to_hand_rect(const std::array<cv::Point2f, 21>& p) {
  constexpr int kSubset[] = {0, 1, 2, 3, 5, 6, 9, 10, 13, 14, 17, 18};
  const cv::Point2f knuckles = 0.5f * (0.5f * (p[5] + p[13]) + p[9]);
  HandRect r;
  r.rotation = rotation_from(p[0], knuckles, 90.0f);
  const float c = std::cos(r.rotation), s = std::sin(r.rotation);
  cv::Point2f lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (int i : kSubset) {  // into the hand's frame
    const cv::Point2f q(c * p[i].x + s * p[i].y, -s * p[i].x + c * p[i].y);
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  }
  const cv::Point2f mid = 0.5f * (lo + hi);
  r.center = {c * mid.x - s * mid.y, s * mid.x + c * mid.y};
  r.width = hi.x - lo.x;
  r.height = hi.y - lo.y;
  return transform_rect(r, 2.0f, 0.0f, -0.1f, true);
}

cv::Point2f adapt_tip(cv::Point2f dip, cv::Point2f tip, bool clockwise, double along,
                      double across) {
  const cv::Point2d t(tip), d = t - cv::Point2d(dip);
  if (!(std::hypot(d.x, d.y) > 1e-6)) return tip;
  const cv::Point2d n = clockwise ? cv::Point2d(-d.y, d.x) : cv::Point2d(d.y, -d.x);
  return cv::Point2f(t + along * d + across * n);
}

}  // namespace handflow::mp
