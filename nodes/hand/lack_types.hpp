// Port types of the Lack 2014 hand pose system (001_..., thesis chapter 3): the segmented hand,
// the palm circle, fingertips, finger clusters, base joints, numbered fingers and the per-frame
// pose estimate. All 2D points are image pixels; depths are millimetres.
#pragma once

#include <array>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "core/packet.hpp"
#include "nodes/synth/hand_model.hpp"

namespace hf::lack {

inline constexpr int kFingers = 5;

// Where the hand is: a point inside it and its depth (Sec. 3.2, the tracker's output).
struct HandSeed {
  cv::Point2f point;
  float depth_mm = 0;
  bool tracked = false;  // from the previous frame's palm centre (false: found by search)
};

// The segmented hand (Sec. 3.2): a full-size 8UC1 mask (255 = hand) and the disc and depth band
// (readings within `band_mm` of `depth_mm`; 0 = not known) it was cut from.
// `roi` bounds the non-zero pixels (every pixel outside it is 0), so readers can restrict their
// work to it; empty = not known (the whole mask). Use mask_roi() to read it.
struct HandSegment {
  cv::Mat mask;
  cv::Point2f seed;
  float radius_px = 0;
  float depth_mm = 0;
  cv::Rect roi;
  float band_mm = 0;
};

// The part of `seg.mask` that can hold hand pixels: `roi` clipped to the mask, or the whole mask.
cv::Rect mask_roi(const HandSegment& seg);

// Full-frame 8UC1 masks reused across frames. A 640x480 mask (300 KiB) is above glibc's mmap
// threshold (128 KiB unless a larger block was freed before), so a fresh one every frame is a new
// mapping whose pages all fault on first touch: on pre-rendered input that made the chain 3-4x
// slower than on live-rendered input (the renderer's large frees raise glibc's threshold). A
// buffer returns to the pool when no packet holds it any more (its reference count is the pool's
// alone); only the rectangle the last user declared is cleared. Thread-safe (parallel nodes).
class MaskPool {
 public:
  // A zeroed mask of `size`; the caller writes non-zero pixels only inside `write` (clipped to
  // the mask). Beyond `capacity` buffers in use at once it returns a plain new mask.
  cv::Mat zeros(cv::Size size, cv::Rect write);
  static constexpr size_t kCapacity = 16;

 private:
  struct Buffer {
    cv::Mat mat;
    cv::Rect dirty;
  };
  std::mutex mu_;
  std::vector<Buffer> buffers_;
};

// The palm (Sec. 3.3): centre, radius (the 2D model's circle) and the palm depth (Sec. 3.5.1).
struct PalmCircle {
  cv::Point2f center;
  float radius = 0;
  float depth_mm = 0;
};

// Fingertips (Sec. 3.4.1) in hull order, each with its depth on the hand.
struct FingertipSet {
  std::vector<cv::Point2f> tips;
  std::vector<float> depth_mm;
};

// One DBSCAN cluster with the fingertip assigned to it (Sec. 3.4.2).
struct FingerCluster {
  std::vector<cv::Point> points;
  cv::Point2f tip;
  float tip_depth_mm = 0;
};

struct FingerClusters {
  std::vector<FingerCluster> clusters;
  int noise_points = 0;
};

// A finger seen in this frame (Sec. 3.4.3): PCA centroid and axis, base joint on the palm circle,
// and the cluster's convex outline for the polygon test of Alg. 6.
struct FingerObservation {
  cv::Point2f tip, centroid, axis, joint;
  float tip_depth_mm = 0;
  std::vector<cv::Point> outline;
  int pixels = 0;
};

struct BaseJoints {
  std::vector<FingerObservation> fingers;
};

// A finger with its number (Sec. 3.4.4); 0 thumb .. 4 little.
struct NumberedFinger {
  bool visible = false;
  cv::Point2f tip, joint, centroid;
  float tip_depth_mm = 0;
};

struct NumberedFingers {
  std::array<NumberedFinger, kFingers> finger;
  bool initialised = false;  // five fingers have been seen and numbered
  PalmCircle palm;
};

// The per-frame result (Sec. 3.5): 3D points relative to the camera (mm) and the joint angles.
struct HandPoseEstimate {
  PalmCircle palm;
  cv::Point3f palm3d;
  std::array<NumberedFinger, kFingers> finger;
  std::array<cv::Point3f, kFingers> tip3d, joint3d;
  hf::synth::HandAngles angles;
};

void to_json(nlohmann::json& j, const HandSeed& v);
void to_json(nlohmann::json& j, const HandSegment& v);
void to_json(nlohmann::json& j, const PalmCircle& v);
void to_json(nlohmann::json& j, const FingertipSet& v);
void to_json(nlohmann::json& j, const FingerClusters& v);
void to_json(nlohmann::json& j, const BaseJoints& v);
void to_json(nlohmann::json& j, const NumberedFingers& v);
void to_json(nlohmann::json& j, const HandPoseEstimate& v);

}  // namespace hf::lack

HF_DECLARE_TYPE(hf::lack::HandSeed, "HandSeed")
HF_DECLARE_TYPE(hf::lack::HandSegment, "HandSegment")
HF_DECLARE_TYPE(hf::lack::PalmCircle, "PalmCircle")
HF_DECLARE_TYPE(hf::lack::FingertipSet, "FingertipSet")
HF_DECLARE_TYPE(hf::lack::FingerClusters, "FingerClusters")
HF_DECLARE_TYPE(hf::lack::BaseJoints, "BaseJoints")
HF_DECLARE_TYPE(hf::lack::NumberedFingers, "NumberedFingers")
HF_DECLARE_TYPE(hf::lack::HandPoseEstimate, "HandPoseEstimate")
