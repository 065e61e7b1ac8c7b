#include "nodes/joints/lack_base_joints.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"

namespace hf::lack {

NodeSpec BaseJointsNode::spec() {
  return SpecBuilder<BaseJointsNode>("lack_base_joints", "joints")
      .summary(
          "PCA per finger cluster and the Algorithm 4 walk to the palm circle: centroid, "
          "axis and base joint of each finger.")
      .reference("Lack 2014, Sec. 3.4.3, Algorithm 4, Figs. 3.16-3.17")
      .input<FingerClusters>("clusters", "finger clusters with tips")
      .input<PalmCircle>("palm", "the palm")
      .output<BaseJoints>("joints", "per finger: tip, centroid, axis, base joint, outline")
      .param(&Params::step_px, "step_px", "walk step along the axis (px)", 0.1, 10)
      .param(&Params::max_steps, "max_steps", "walk at most this many steps (thesis: 40)", 1, 10000)
      .parallel()
      .example(
          "- id: joints\n  type: lack_base_joints\n"
          "  inputs: { clusters: clusters.clusters, palm: palm.palm }")
      .build();
}

FingerObservation base_joint(const FingerCluster& c, const PalmCircle& palm,
                             const BaseJointsParams& p) {
  FingerObservation f;
  f.tip = c.tip;
  f.tip_depth_mm = c.tip_depth_mm;
  f.pixels = static_cast<int>(c.points.size());
  if (c.points.empty()) return f;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const cv::Point& q : c.points) mean += Eigen::Vector2d(q.x, q.y);
  mean /= static_cast<double>(c.points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const cv::Point& q : c.points) {
    const Eigen::Vector2d d = Eigen::Vector2d(q.x, q.y) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Eigen::Vector2d e = eig.eigenvectors().col(1);  // largest eigenvalue last
  const Eigen::Vector2d cp(palm.center.x, palm.center.y);
  if (e.dot(mean - cp) < 0) e = -e;  // e points away from the palm, so Cf - e*j approaches it
  f.centroid = cv::Point2f(static_cast<float>(mean.x()), static_cast<float>(mean.y()));
  f.axis = cv::Point2f(static_cast<float>(e.x()), static_cast<float>(e.y()));
  bool found = false;
  for (int j = 0; j <= p.max_steps; ++j) {
    const Eigen::Vector2d q = mean - e * (j * p.step_px);
    if ((q - cp).norm() < palm.radius) {
      f.joint = cv::Point2f(static_cast<float>(q.x()), static_cast<float>(q.y()));
      found = true;
      break;
    }
  }
  if (!found) {
    const Eigen::Vector2d d = (mean - cp).normalized() * palm.radius + cp;
    f.joint = cv::Point2f(static_cast<float>(d.x()), static_cast<float>(d.y()));
  }
  cv::convexHull(c.points, f.outline);
  return f;
}

void BaseJointsNode::process(ProcessContext& ctx) {
  const FingerClusters* clusters = ctx.get<FingerClusters>("clusters");
  const PalmCircle* palm = ctx.get<PalmCircle>("palm");
  if (!clusters || !palm) return;
  BaseJoints out;
  for (const FingerCluster& c : clusters->clusters) out.fingers.push_back(base_joint(c, *palm, p_));
  ctx.emit("joints", std::move(out));
}

HF_REGISTER_NODE(BaseJointsNode)

}  // namespace hf::lack
