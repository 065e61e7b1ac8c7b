// hand_model_render: the thesis' "3D simulation" view (001_..., Sec. 3.1.2, Fig. 3.3, Fig. 1.2):
// the hand model of nodes/synth/hand_model.hpp driven by joint angles (e.g. the angles a pose
// estimator computed, Sec. 3.5.2), drawn beside the camera image. As in the thesis the palm is
// fixed (`view: front` or `side`, Fig. 3.3a/b); `view: camera` instead places the model at the
// input pose, seen through the Kinect-like camera of synthetic_rgbd, for overlays. Angle
// conventions: hand_model.hpp (flexion 0 = straight, positive towards the palm).
//
// Inputs: angles (HandAngles), pose (HandPose, optional; used by view: camera)
// Outputs: image (Mat 8UC3 BGR)
// Parameters: view (front | side | camera), width, height, hand_scale, forearm
//
//   - id: simulation
//     type: hand_model_render
//     inputs: { angles: pose_estimator.angles }
//     params: { view: front }
#pragma once

#include <string>

#include "core/mat.hpp"
#include "nodes/synth/hand_model.hpp"

namespace hf::synth {

struct HandModelRenderParams {
  std::string view = "front";
  int width = 320;
  int height = 320;
  double hand_scale = 1.0;
  bool forearm = false;
};

class HandModelRender final : public Node {
 public:
  using Params = HandModelRenderParams;
  static NodeSpec spec();
  explicit HandModelRender(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  HandModel model_;
};

// The image hand_model_render draws (also for tests and examples).
cv::Mat render_hand_model(const HandModel& model, const HandAngles& angles, const HandPose* pose,
                          const HandModelRenderParams& p);

}  // namespace hf::synth
