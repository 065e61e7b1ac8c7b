#include "nodes/ar/hand_pose.hpp"

#include <cmath>

#include "core/registry.hpp"
#include "nodes/stereo/calibration_file.hpp"

namespace hf::nodes {

NodeSpec HandPose::spec() {
  return SpecBuilder<HandPose>("hand_pose", "ar")
      .summary(
          "Hand coordinate system from palm centre, middle tip and thumb tip; 6DOF pose by "
          "the paper's steps 1-7 / eq. (3) (checked against the axes); cube and axes "
          "projected into the rectified left image.")
      .reference("Ng, Tan, Wong, Sec. III-D, eq. (3); Sec. IV (5 cm cube, 10 cm axes)")
      .input<HandFeatures3D>("points", "palm centre, middle fingertip, thumb tip (mm)")
      .output<HandFramePose>("pose", "R, t, eq. (3) angles, projected cube and axes")
      .param(&Params::calibration, "calibration",
             "stereo calibration YAML (P1); relative: first under the run's output folder")
      .param(&Params::cube_mm, "cube_mm", "cube side (mm)", 0.1, 1e4)
      .param(&Params::axes_mm, "axes_mm", "axis length (mm)", 0.1, 1e4)
      .parallel()
      .example(
          "- id: pose\n  type: hand_pose\n  inputs: { points: points.points }\n"
          "  params: { calibration: stereo_rig.yml, cube_mm: 50, axes_mm: 100 }")
      .build();
}

cv::Matx33d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
cv::Matx33d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}
cv::Matx33d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

bool hand_axes(const cv::Vec3d& O, const cv::Vec3d& X, const cv::Vec3d& A, cv::Matx33d& R) {
  const cv::Vec3d ox = X - O, oa = A - O;
  const cv::Vec3d n = ox.cross(oa);
  if (cv::norm(ox) < 1e-9 || cv::norm(n) < 1e-9 * cv::norm(ox) * cv::norm(oa)) return false;
  const cv::Vec3d x = ox / cv::norm(ox), z = n / cv::norm(n), y = z.cross(x);
  R = cv::Matx33d(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
  return true;
}

void eq3_angles(const cv::Matx33d& R, double& phi, double& theta, double& varphi) {
  const cv::Vec3d z(R(0, 2), R(1, 2), R(2, 2)), y(R(0, 1), R(1, 1), R(2, 1));
  // Step 3: Rx(phi) z has no y component.
  phi = std::atan2(z[1], z[2]);
  const cv::Vec3d z1 = rot_x(phi) * z;
  // Step 5: Ry(theta) z1 has no x component (and a positive z one).
  theta = std::atan2(-z1[0], z1[2]);
  // Step 7: Rz(varphi) maps the rotated y-axis (in the XY-plane now) onto the camera y-axis.
  const cv::Vec3d y2 = rot_y(theta) * (rot_x(phi) * y);
  varphi = std::atan2(y2[0], y2[1]);
}

std::array<cv::Vec3d, 8> cube_corners(double s) {
  const double h = s / 2;
  return {cv::Vec3d(-h, -h, 0),  cv::Vec3d(h, -h, 0),  cv::Vec3d(h, h, 0),  cv::Vec3d(-h, h, 0),
          cv::Vec3d(-h, -h, -s), cv::Vec3d(h, -h, -s), cv::Vec3d(h, h, -s), cv::Vec3d(-h, h, -s)};
}

cv::Point2d project(const cv::Matx34d& P, const cv::Vec3d& X) {
  const cv::Vec3d h = P * cv::Vec4d(X[0], X[1], X[2], 1.0);
  return {h[0] / h[2], h[1] / h[2]};
}

bool estimate_hand_pose(const HandFeatures3D& pts, const cv::Matx34d& P, double cube_mm,
                        double axes_mm, HandFramePose& out) {
  const cv::Vec3d O(pts.palm), X(pts.middle), A(pts.thumb);
  cv::Matx33d R_axes;
  if (!hand_axes(O, X, A, R_axes)) return false;
  double phi, theta, varphi;
  eq3_angles(R_axes, phi, theta, varphi);
  const cv::Matx33d M = rot_z(varphi) * rot_y(theta) * rot_x(phi);
  out.R = M.t();
  out.t = O;  // step 1
  double residual = 0;
  for (int i = 0; i < 9; ++i) residual = std::max(residual, std::abs(out.R.val[i] - R_axes.val[i]));
  out.eq3_residual = residual;
  out.phi = phi * 180 / CV_PI;
  out.theta = theta * 180 / CV_PI;
  out.varphi = varphi * 180 / CV_PI;
  const auto corners = cube_corners(cube_mm);
  for (int i = 0; i < 8; ++i) out.cube2d[i] = project(P, out.R * corners[i] + out.t);
  const cv::Vec3d ends[4] = {{0, 0, 0}, {axes_mm, 0, 0}, {0, axes_mm, 0}, {0, 0, -axes_mm}};
  for (int i = 0; i < 4; ++i) out.axes2d[i] = project(P, out.R * ends[i] + out.t);
  out.palm_middle_mm = cv::norm(X - O);
  return true;
}

void HandPose::open(const NodeEnv& env) {
  const synth::StereoRig rig = load_calibration(p_.calibration, env);
  cv::Mat p;
  rig.P1.convertTo(p, CV_64F);
  P_ = cv::Matx34d(p.ptr<double>());
}

void HandPose::process(ProcessContext& ctx) {
  const HandFeatures3D* pts = ctx.get<HandFeatures3D>("points");
  if (!pts) return;
  HandFramePose pose;
  if (estimate_hand_pose(*pts, P_, p_.cube_mm, p_.axes_mm, pose)) ctx.emit("pose", pose);
}

HF_REGISTER_NODE(HandPose)

}  // namespace hf::nodes
