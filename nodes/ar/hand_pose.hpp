// hand_pose: the hand coordinate system (HCS) and the 6DOF pose of the hand relative to the camera
// (Ng, Tan, Wong, 000_..., Sec. III-D, eq. (3)), and the virtual objects of Sec. IV projected into
// the rectified left image: a cube of side cube_mm (5 cm) standing on the palm and axes of length
// axes_mm (10 cm).
//
// HCS: origin O = palm centre; x = OX / |OX| (X the middle fingertip); z = OX x OA / |..| (A the
// thumb tip); y = z x x. R_axes = [x y z] maps HCS to camera coordinates, t = O (step 1).
// Eq. (3) as the paper's steps 2-7: phi about the camera x-axis brings the HCS z-axis into the
// camera XZ-plane, theta about y aligns it with the camera z-axis, varphi about z aligns the HCS
// y-axis with the camera y-axis; then Rz(varphi) Ry(theta) Rx(phi) rotates the HCS axes onto the
// camera axes, i.e. it is R_axes^T. The node computes both and reports the largest element of
// |(Rz Ry Rx)^T - R_axes| as eq3_residual (~1e-16); the emitted R is the eq. (3) one.
// The cube spans x, y in [-s/2, s/2] and z in [-s, 0]: z = OX x OA points away from the camera
// when the palm faces it, so the cube stands out of the palm towards the viewer; the z-axis is
// drawn on that side too (axes2d[3] = the end of -z).
//
// Inputs: points (HandFeatures3D)   Outputs: pose (HandFramePose; empty when points is)
// Parameters: calibration (P1 for the projection), cube_mm, axes_mm
//
//   - id: pose
//     type: hand_pose
//     inputs: { points: points.points }
//     params: { calibration: stereo_rig.yml, cube_mm: 50, axes_mm: 100 }
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

struct HandPoseParams {
  std::string calibration = "stereo_rig.yml";
  double cube_mm = 50, axes_mm = 100;
};

// R_axes = [x y z] from O, X (middle tip), A (thumb tip); false when the points are degenerate.
bool hand_axes(const cv::Vec3d& O, const cv::Vec3d& X, const cv::Vec3d& A, cv::Matx33d& R);
// The paper's steps 3, 5, 7: angles (radians) such that Rz(varphi) Ry(theta) Rx(phi) R = I.
void eq3_angles(const cv::Matx33d& R, double& phi, double& theta, double& varphi);
cv::Matx33d rot_x(double a);
cv::Matx33d rot_y(double a);
cv::Matx33d rot_z(double a);
// Pose from the three points; cube and axes projected with the 3x4 projection P.
bool estimate_hand_pose(const HandFeatures3D& pts, const cv::Matx34d& P, double cube_mm,
                        double axes_mm, HandFramePose& out);
// The cube corners in HCS (bottom face on the palm 0-3, top face 4-7).
std::array<cv::Vec3d, 8> cube_corners(double side_mm);
cv::Point2d project(const cv::Matx34d& P, const cv::Vec3d& X);

class HandPose final : public Node {
 public:
  using Params = HandPoseParams;
  static NodeSpec spec();
  explicit HandPose(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  cv::Matx34d P_;
};

}  // namespace hf::nodes
