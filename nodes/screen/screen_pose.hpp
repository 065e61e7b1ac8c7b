// screen_pose: the screen plane's pose from its four corners (002_..., Sec. II-E "2D Image to
// 3D World Coordinate Mapping"; the public code loads the calibration and relates image and world
// by R, t): cv::solvePnP (IPPE for a planar square-ish target) with the screen's physical size
// width_mm x height_mm as the model, corners TL, TR, BR, BL at z = 0, origin top-left, x right,
// y down. The intrinsics come from a calibration file (OpenCV FileStorage with camera_matrix /
// distortion_coefficients, or M1 / D1, as calibrate_camera writes) or, without one, from fx, fy,
// cx, cy (cx, cy < 0 = the image centre) and no distortion.
//
// Inputs: quad (ScreenQuad)   Outputs: pose (ScreenPose; empty when PnP fails)
// Parameters: width_mm, height_mm, calibration, fx, fy, cx, cy
//
//   - id: pose
//     type: screen_pose
//     inputs: { quad: refined.quad }
//     params: { width_mm: 344, height_mm: 194, fx: 560, fy: 560 }
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct ScreenPoseParams {
  double width_mm = 344, height_mm = 194;
  std::string calibration;
  double fx = 560, fy = 560, cx = -1, cy = -1;
};

class ScreenPoseNode final : public Node {
 public:
  using Params = ScreenPoseParams;
  static NodeSpec spec();
  explicit ScreenPoseNode(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  cv::Mat K_, dist_;
};

}  // namespace hf::nodes
