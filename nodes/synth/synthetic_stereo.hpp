// synthetic_stereo: a calibrated webcam pair (640x480 each, baseline `baseline_mm`, default
// 60 mm) looking at a posable hand in a room, the input of the AR paper (000_..., Sec. III-A:
// undistortion and rectification, Fig. 6: palm at 300 and 400 mm). Both views are rendered
// through the ideal pinhole of each camera and then distorted with the rig's true lens model, so
// undistortion and rectification matter; the two cameras differ slightly in intrinsics and are
// rotated by a fraction of a degree. The skin texture is attached to the hand, so the same surface
// point looks alike in both views.
//
// The rig's true calibration (nodes/synth/stereo_rig.hpp) is written at open() to
// `calibration_out` when given, as an OpenCV FileStorage YAML with M1 D1 M2 D2 R T E F R1 R2 P1
// P2 Q image_width image_height, the layout the calibration graphs write.
//
// Sequences: as synthetic_rgbd (nodes/synth/sequences.hpp); the default is palm_pose.
//
// Outputs: left, right (Mat 8UC3 BGR, distorted), mask, mask_right (Mat 8UC1, the true hand
//   silhouette of each view, distorted like it, 255 = hand), truth (GroundTruth with the 2D
//   points in both views)
// Parameters: sequence, seed, repeat, frames, fps, clutter, hand_scale, skin_tone, forearm,
//   color_noise, motion_blur, baseline_mm, distortion (scales the lens distortion, 0 = none),
//   calibration_out
//
//   - id: stereo
//     type: synthetic_stereo
//     params: { sequence: palm_pose, calibration_out: stereo_rig.yml }
#pragma once

#include <memory>

#include "core/mat.hpp"
#include "nodes/synth/sensors.hpp"

namespace hf::synth {

class SyntheticStereo final : public Node {
 public:
  using Params = StereoConfig;
  static NodeSpec spec();
  explicit SyntheticStereo(const Params& p);
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override { next_ = 0; }
  int64_t expected_frames() const override { return frames_; }

 private:
  Params p_;
  int64_t frames_ = 0, next_ = 0;
  std::unique_ptr<StereoSensor> sensor_;
};

}  // namespace hf::synth
