#include "nodes/filter/lack_kalman.hpp"

#include "core/registry.hpp"

namespace hf::lack {

PointKalman::Mat4 PointKalman::transition() {
  Mat4 a = Mat4::Identity();
  a(0, 2) = 1;
  a(1, 3) = 1;
  return a;
}

PointKalman::PointKalman(double q, double r, double p0)
    : A_(transition()),
      Q_(Mat4::Identity() * q),
      P_(Mat4::Identity() * p0),
      P0_(Mat4::Identity() * p0),
      R_(Eigen::Matrix2d::Identity() * r) {
  H_.setZero();
  H_(0, 0) = 1;
  H_(1, 1) = 1;
}

void PointKalman::init(const Eigen::Vector2d& z) {
  x_ << z.x(), z.y(), 0, 0;
  P_ = P0_;
  init_ = true;
}

Eigen::Vector2d PointKalman::step(const Eigen::Vector2d& z) {
  if (!init_) {
    init(z);
    return z;
  }
  const Vec4 xp = A_ * x_;                        // (3.4), no control input
  const Mat4 Pp = A_ * P_ * A_.transpose() + Q_;  // (3.5)
  const Eigen::Matrix2d S = H_ * Pp * H_.transpose() + R_;
  const Eigen::Matrix<double, 4, 2> K = Pp * H_.transpose() * S.inverse();  // (3.6)
  x_ = xp + K * (z - H_ * xp);                                              // (3.7)
  P_ = (Mat4::Identity() - K * H_) * Pp;                                    // (3.8)
  return H_ * x_;
}

NodeSpec Kalman::spec() {
  return SpecBuilder<Kalman>("lack_kalman", "filter")
      .summary(
          "Constant-velocity Kalman filters (Eigen) for the palm centre and each base joint "
          "with the thesis' A, Q, R; reinitialised on undefined status.")
      .reference("Lack 2014, Sec. 3.6.1 (Eqs. 3.1-3.8), Sec. 3.6.3")
      .input<NumberedFingers>("fingers", "numbered fingers with the palm")
      .output<NumberedFingers>("fingers", "the same with smoothed palm centre and joints")
      .output<PalmCircle>("palm", "the smoothed palm")
      .param(&Params::q_palm, "q_palm", "process noise of the palm filter", 0, 1e6)
      .param(&Params::r_palm, "r_palm", "measurement noise of the palm filter", 1e-12, 1e6)
      .param(&Params::q_joints, "q_joints", "process noise of the joint filters", 0, 1e6)
      .param(&Params::r_joints, "r_joints", "measurement noise of the joint filters", 1e-12, 1e6)
      .param(&Params::p0, "p0", "initial state covariance", 0, 1e9)
      .param(&Params::width, "width", "image width (palm outside = undefined status)", 1, 100000)
      .param(&Params::height, "height", "image height", 1, 100000)
      .example("- id: kalman\n  type: lack_kalman\n  inputs: { fingers: numbering.fingers }")
      .build();
}

Kalman::Kalman(const Params& p)
    : p_(p),
      palm_(p.q_palm, p.r_palm, p.p0),
      joint_{PointKalman(p.q_joints, p.r_joints, p.p0), PointKalman(p.q_joints, p.r_joints, p.p0),
             PointKalman(p.q_joints, p.r_joints, p.p0), PointKalman(p.q_joints, p.r_joints, p.p0),
             PointKalman(p.q_joints, p.r_joints, p.p0)} {}

void Kalman::reset() {
  *this = Kalman(p_);
}

void Kalman::process(ProcessContext& ctx) {
  const NumberedFingers* in = ctx.get<NumberedFingers>("fingers");
  if (!in) return reset();
  const cv::Point2f c = in->palm.center;
  if (c.x < 0 || c.y < 0 || c.x >= p_.width || c.y >= p_.height) return reset();
  NumberedFingers out = *in;
  const Eigen::Vector2d pc = palm_.step({c.x, c.y});
  const cv::Point2f shift(static_cast<float>(pc.x()) - c.x, static_cast<float>(pc.y()) - c.y);
  out.palm.center += shift;
  for (int f = 0; f < kFingers; ++f) {
    NumberedFinger& nf = out.finger[f];
    if (!nf.visible) {
      joint_[f] = PointKalman(p_.q_joints, p_.r_joints, p_.p0);
      continue;
    }
    const Eigen::Vector2d j = joint_[f].step({nf.joint.x, nf.joint.y});
    nf.joint = cv::Point2f(static_cast<float>(j.x()), static_cast<float>(j.y()));
  }
  ctx.emit("palm", out.palm);
  ctx.emit("fingers", std::move(out));
}

HF_REGISTER_NODE(Kalman)

}  // namespace hf::lack
