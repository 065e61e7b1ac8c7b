// The ground truth the synthetic sensors emit with every frame (port type "GroundTruth"), and its
// JSON form (also the per-frame line of a rendered dataset, read back by dataset_source).
//
// 3D points are in the (left) camera frame in millimetres; 2D points are pixel coordinates in the
// emitted image (after lens distortion, where the sensor applies it).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "core/packet.hpp"
#include "nodes/synth/hand_model.hpp"

namespace hf::synth {

// One finger. Joints: base (MCP), middle (PIP; thumb: IP), top (DIP; thumb: none), tip (the
// extreme point of the finger surface).
struct FingerTruth {
  std::array<cv::Point3d, 4> joints3d;
  std::array<cv::Point2d, 4> joints2d;
  std::array<cv::Point2d, 4> joints2d_right;  // stereo only
  // The finger's phalanges cover at least kMinVisiblePixels pixels in the (left) image, i.e. it is
  // not hidden behind the palm or out of view.
  bool visible = false;
  int visible_pixels = 0;
};

inline constexpr int kMinVisiblePixels = 20;

struct GroundTruth {
  int64_t frame = 0;
  double time_s = 0;
  std::string sensor;  // rgbd, stereo, egocentric
  std::string sequence;
  int repetition = 0;
  bool hand_present = false;
  // The palm centre on the palm surface facing the (left) camera, where the line of sight through
  // the hand frame origin meets it (what a depth camera measures there), and its projections;
  // `palm_center_model` is the hand frame origin in the palm's mid-plane.
  cv::Point3d palm_center3d, palm_center_model;
  cv::Point2d palm_center2d, palm_center2d_right;
  std::array<FingerTruth, kFingers> fingers;
  HandAngles angles;
  HandPose pose;
  double hand_scale = 1;
  unsigned scripted_visible = 0x1f;  // bit f: the script means finger f to be visible
  bool holding = false;
  int hand_pixels = 0;  // pixels of the hand (with forearm) in the (left) image
  bool stereo = false;
  bool egocentric = false;
  // Egocentric: the corners of the primary display's lit area and of its bezel's outer edge, in
  // the order top-left, top-right, bottom-right, bottom-left, and the gesture being performed.
  // `screen_visible` false: no lit display in view (display style none); the corners are then
  // those of the switched-off or closed laptop's display area (or where it would be).
  std::array<cv::Point2d, 4> screen_corners, bezel_corners;
  bool screen_visible = true;
  std::string display = "laptop";  // the display style: laptop, monitor, tv, none
  std::string gesture = "none";
  int gesture_index = -1;
};

void to_json(nlohmann::json& j, const GroundTruth& g);
void from_json(const nlohmann::json& j, GroundTruth& g);

}  // namespace hf::synth

HF_DECLARE_TYPE(hf::synth::GroundTruth, "GroundTruth")
