// Kinematic model of a right hand: palm, thumb (fixed metacarpal + two phalanges) and four fingers
// of three phalanges each, posed by joint angles and a 6DOF pose; the kinematics of the thesis'
// 3D model (001_..., Sec. 3.1.2, Table 3.1, Fig. 3.3): two DOF at each base joint (abduction,
// flexion), one at each upper joint; the thumb with two DOF at its base and one at its middle
// joint.
//
// Conventions (all distances in millimetres, all angles in degrees):
// - Hand frame: origin at the palm centre, in the palm's mid-plane; +x towards the thumb (radial
//   side), +y towards the fingertips (distal), +z out of the palm (palmar normal). For a right hand
//   this frame is right-handed.
// - Pose: X_camera = R * (scale * X_hand) + t. R's columns are the hand axes in camera coordinates
//   (OpenCV camera: x right, y down, z forward); t is the palm centre in the camera frame.
//   Palm towards the camera, fingers up: R = diag(1, -1, -1). Back of the hand towards the camera,
//   fingers up: R = diag(-1, -1, 1) (the thumb is then on the image's left).
// - Finger angles (FingerAngles): `abduction` rotates the finger about the palm normal at its base
//   joint, positive towards the thumb side, 0 = the finger's rest direction (slightly fanned);
//   `base`, `middle`, `top` are flexion angles at the base (MCP), middle (PIP) and top (DIP)
//   joints, each relative to the previous phalanx: 0 = straight, positive = bending towards the
//   palm side, as in the thesis' Fig. 5.1 (theta2, theta3, theta4 in the y/z plane), where 85-90 is
//   a finger contracted into the palm and negative values bend backwards (hyperextension).
// - Thumb: `abduction` swings it away from the index finger (positive) about the palm normal at its
//   base joint; `base` flexes it across the palm (towards the little finger, on the palm side);
//   `middle` flexes its interphalangeal joint; `top` is unused (the thumb has two phalanges).
// Finger indices: 0 thumb, 1 index, 2 middle, 3 ring, 4 little (the thesis' numbering).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/packet.hpp"

namespace hf::synth {

inline constexpr int kFingers = 5;
extern const std::array<const char*, kFingers> kFingerNames;  // thumb, index, middle, ring, little

struct FingerAngles {
  double abduction = 0, base = 0, middle = 0, top = 0;
};

// The joint angles of the whole hand; what a pose estimator (the thesis' Sec. 3.5.2) produces.
struct HandAngles {
  std::array<FingerAngles, kFingers> finger;
};

// Where the hand is: X_camera = R * (scale * X_hand) + t (see the conventions above).
struct HandPose {
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t{0, 0, 400};
};

// Rotation about the camera axes, applied after `base`: Rz(z) * Ry(y) * Rx(x) * base (degrees).
cv::Matx33d rotate_camera_axes(const cv::Matx33d& base, double x_deg, double y_deg, double z_deg);
// Palm towards the camera, fingers up (image -y).
cv::Matx33d palm_facing_camera();
// Back of the hand towards the camera, fingers up.
cv::Matx33d back_facing_camera();

// Named postures.
HandAngles open_hand();      // fingers straight and spread, thumb out
HandAngles relaxed_hand();   // slightly flexed, fingers together
HandAngles pointing_hand();  // index straight, the others curled, thumb tucked
// A finger bent fully into the palm (the thesis' hidden finger, Alg. 9/10: theta2 85, theta3 75).
FingerAngles hidden_finger(int finger);
// Open hand with the fingers whose bit is not in `visible` (bit i = finger i) hidden.
HandAngles occlusion_posture(unsigned visible_mask);

HandAngles lerp(const HandAngles& a, const HandAngles& b, double w);

// Model dimensions at scale 1: palm 85 mm wide and 89 mm long, middle finger 77 mm from its base
// joint to the tip, palm centre to middle fingertip 101 mm (the AR paper's 10 cm).
struct HandDimensions {
  std::array<cv::Vec3d, kFingers>
      base_joint;  // thumb: its base (MCP) joint, at the metacarpal's end
  std::array<std::array<double, 3>, kFingers>
      length;  // phalanx lengths; the last reaches the tip surface
  std::array<std::array<double, 3>, kFingers> radius;
  std::array<double, kFingers> rest_splay;  // rest direction in the palm plane, degrees towards +x
  cv::Vec3d thumb_cmc{22, -34, 6};          // where the thumb metacarpal starts
};
const HandDimensions& default_dimensions();

// Positions of a posed hand in camera coordinates.
struct HandSkeleton {
  cv::Point3d palm_center;  // the hand frame origin (palm mid-plane)
  cv::Vec3d palm_normal;    // +z of the hand frame in camera coordinates (palmar side)
  // Per finger: base joint, middle joint, top joint (thumb: its base joint repeated), tip (the
  // extreme point of the finger surface, where a contour-based detector finds it).
  std::array<std::array<cv::Point3d, 4>, kFingers> joints;
  double scale = 1;
};

// Labels written into the label buffer (0 = nothing rendered).
enum Label : uint8_t {
  kLabelNone = 0,
  kLabelPalm = 1,     // palm and thumb metacarpal (thenar)
  kLabelFinger0 = 2,  // 2..6: the phalanges of finger 0..4
  kLabelForearm = 7,
  kLabelScene = 10,      // static background objects
  kLabelDistractor = 11  // skin-coloured objects that are no hand
};
inline bool is_hand_label(uint8_t l) {
  return l >= kLabelPalm && l <= kLabelForearm;
}

struct Capsule {
  cv::Vec3d a, b;
  double r;
  uint8_t label;
};

class HandModel {
 public:
  explicit HandModel(const HandDimensions& dims = default_dimensions()) : dims_(dims) {}

  HandSkeleton skeleton(const HandAngles& angles, const HandPose& pose, double scale) const;
  // The capsules of the posed hand in camera coordinates (wrist and forearm last when present).
  std::vector<Capsule> capsules(const HandAngles& angles, const HandPose& pose, double scale,
                                bool forearm) const;

 private:
  struct Chain {
    std::array<cv::Vec3d, 4> p;  // hand frame: joints and the tip-sphere centre...
    cv::Vec3d tip;               // ...and the tip surface point
  };
  Chain chain(int finger, const FingerAngles& a) const;

  HandDimensions dims_;
};

// JSON forms (degrees, millimetres).
void to_json(nlohmann::json& j, const FingerAngles& a);
void from_json(const nlohmann::json& j, FingerAngles& a);
void to_json(nlohmann::json& j, const HandAngles& a);
void from_json(const nlohmann::json& j, HandAngles& a);
void to_json(nlohmann::json& j, const HandPose& p);
void from_json(const nlohmann::json& j, HandPose& p);

}  // namespace hf::synth

HF_DECLARE_TYPE(hf::synth::HandAngles, "HandAngles")
HF_DECLARE_TYPE(hf::synth::HandPose, "HandPose")
