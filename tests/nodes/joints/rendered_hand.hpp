// A model hand rendered for the joint-angle tests: depth, finger clusters and numbered fingers
// as the chain's earlier stages would give them, from the renderer's own truth.
#pragma once

#include <cmath>

#include "nodes/hand/lack_types.hpp"
#include "nodes/synth/hand_model.hpp"
#include "nodes/synth/raster.hpp"

namespace hf::lack::test {

using hf::synth::HandAngles;

// The model hand (the synthetic one, or one of other `dims`), palm towards the camera at 750 mm,
// rendered by ray casting: its 16UC1 depth,
// the finger clusters (each finger's pixels outside the palm circle, as lack_finger_clusters
// leaves them) and the numbered fingers (true tips, palm circle at the true palm centre).
struct Scene {
  cv::Mat depth;
  FingerClusters clusters;
  NumberedFingers fingers;
};

// `R`: the hand's rotation (X_camera = R X_hand + t, nodes/synth/hand_model.hpp).
inline Scene render_posed(const HandAngles& angles, const cv::Matx33d& R,
                          const hf::synth::HandDimensions& dims = hf::synth::default_dimensions()) {
  const hf::synth::Camera cam;
  hf::synth::HandPose pose;
  pose.R = R;
  pose.t = {-40, 20, 750};
  const hf::synth::HandModel model(dims);
  hf::synth::Rasterizer rast(cam);
  hf::synth::Buffers buf;
  buf.reset(cam);
  for (const auto& c : model.capsules(angles, pose, 1, false))
    rast.draw(hf::synth::Primitive::capsule(c.a, c.b, c.r, c.label, 0), buf);
  Scene s;
  s.depth = cv::Mat(buf.depth.size(), CV_16UC1, cv::Scalar(0));
  for (int y = 0; y < s.depth.rows; ++y)
    for (int x = 0; x < s.depth.cols; ++x) {
      const float z = buf.depth.at<float>(y, x);
      if (std::isfinite(z)) s.depth.at<uint16_t>(y, x) = static_cast<uint16_t>(std::lround(z));
    }
  const hf::synth::HandSkeleton sk = model.skeleton(angles, pose, 1);
  const cv::Point2d pc = cam.project(sk.palm_center);
  s.fingers.initialised = true;
  s.fingers.palm.center = cv::Point2f(pc);
  s.fingers.palm.radius = 30;
  s.fingers.palm.depth_mm = s.depth.at<uint16_t>(cvRound(pc.y), cvRound(pc.x));
  for (int f = 0; f < kFingers; ++f) {
    FingerCluster c;
    for (int y = 0; y < s.depth.rows; ++y)
      for (int x = 0; x < s.depth.cols; ++x)
        if (buf.label.at<uint8_t>(y, x) == hf::synth::kLabelFinger0 + f &&
            std::hypot(x - pc.x, y - pc.y) > s.fingers.palm.radius)
          c.points.emplace_back(x, y);
    const cv::Point2d tip = cam.project(sk.joints[f][3]);
    c.tip = cv::Point2f(tip);
    NumberedFinger& g = s.fingers.finger[f];
    g.visible = c.points.size() > 20;
    g.tip = c.tip;
    g.joint = cv::Point2f(cam.project(sk.joints[f][0]));
    g.tip_depth_mm = static_cast<float>(sk.joints[f][3].z);
    if (g.visible) s.clusters.clusters.push_back(std::move(c));
  }
  return s;
}

inline Scene render(const HandAngles& angles, double tilt_deg = 0,
                    const hf::synth::HandDimensions& dims = hf::synth::default_dimensions()) {
  return render_posed(
      angles, hf::synth::rotate_camera_axes(hf::synth::palm_facing_camera(), tilt_deg, 0, 0), dims);
}

inline HandAngles bent(double base, double middle, double top) {
  HandAngles a = hf::synth::open_hand();
  for (int f = 1; f < kFingers; ++f) a.finger[f] = {0, base, middle, top};
  return a;
}

}  // namespace hf::lack::test
