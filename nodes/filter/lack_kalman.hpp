// lack_kalman: Kalman filters for the palm centre and the base joints (Lack 2014, Sec. 3.6.1,
// Eqs. 3.1-3.8, Fig. 3.22): one constant-velocity filter per point, state (x, y, vx, vy),
// measurement (x, y), with the thesis' A (unit time step) and its noise levels as defaults:
// Q_palm = 1e-4, R_palm = 1e-4, Q_joints = 1e-2, R_joints = 1e-1. The thesis prints Q and R as the
// level times a matrix of ones, which is singular (a covariance of perfectly correlated noise);
// they are read as the level times the identity, what OpenCV's setIdentity(cov, level) gives.
// Reinitialisation (Sec. 3.6.3): a palm outside the image, or a missing palm, resets all
// filters; a finger that becomes visible starts its joint filter at its measurement. Serial.
//
// Inputs: fingers (NumberedFingers, with the palm)
// Outputs: fingers (NumberedFingers, smoothed palm centre and joints), palm (PalmCircle, smoothed)
// Parameters: q_palm, r_palm, q_joints, r_joints, p0 (initial covariance), width, height
//
//   - id: kalman
//     type: lack_kalman
//     inputs: { fingers: numbering.fingers }
#pragma once

#include <Eigen/Dense>
#include <array>

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

// x_k = A x_{k-1}, z_k = H x_k; predict (3.4, 3.5) and correct (3.6-3.8).
class PointKalman {
 public:
  using Vec4 = Eigen::Vector4d;
  using Mat4 = Eigen::Matrix4d;
  PointKalman(double q, double r, double p0);
  void init(const Eigen::Vector2d& z);
  Eigen::Vector2d step(const Eigen::Vector2d& z);
  bool initialised() const { return init_; }
  const Vec4& state() const { return x_; }
  const Mat4& covariance() const { return P_; }
  static Mat4 transition();

 private:
  Mat4 A_, Q_, P_, P0_;
  Eigen::Matrix<double, 2, 4> H_;
  Eigen::Matrix2d R_;
  Vec4 x_ = Vec4::Zero();
  bool init_ = false;
};

struct KalmanParams {
  double q_palm = 1e-4;
  double r_palm = 1e-4;
  double q_joints = 1e-2;
  double r_joints = 1e-1;
  double p0 = 1;
  int width = 640;
  int height = 480;
};

class Kalman final : public Node {
 public:
  using Params = KalmanParams;
  static NodeSpec spec();
  explicit Kalman(const Params& p);
  void process(ProcessContext& ctx) override;
  void reset() override;

 private:
  Params p_;
  PointKalman palm_;
  std::array<PointKalman, kFingers> joint_;
};

}  // namespace hf::lack
