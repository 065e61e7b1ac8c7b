#include "nodes/synth/hand_model_render.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"
#include "nodes/synth/raster.hpp"

namespace hf::synth {

NodeSpec HandModelRender::spec() {
  return SpecBuilder<HandModelRender>("hand_model_render", "synth")
      .summary(
          "The thesis' 3D simulation: the hand model posed by (estimated) joint angles, drawn "
          "with a fixed palm from the front or side, or at the given pose through the "
          "synthetic Kinect camera.")
      .reference("001_... (Lack 2014) Sec. 3.1.2, Fig. 3.3, Table 3.1; angles as Sec. 3.5.2")
      .input<HandAngles>("angles", "joint angles in degrees (hand_model.hpp conventions)")
      .optional_input<HandPose>("pose", "hand pose in the camera frame (view: camera)")
      .output<cv::Mat>("image", "8UC3 BGR rendering of the model", {"8UC3"})
      .choice(&Params::view, "view",
              "front / side: fixed palm (thesis Fig. 3.3); camera: at the pose",
              {"front", "side", "camera"})
      .param(&Params::width, "width", "image width", 16, 4096)
      .param(&Params::height, "height", "image height", 16, 4096)
      .param(&Params::hand_scale, "hand_scale", "model size (1 = palm 85x89 mm)", 0.5, 1.5)
      .param(&Params::forearm, "forearm", "draw the forearm")
      .parallel()
      .example(
          "- id: simulation\n  type: hand_model_render\n  inputs: { angles: pose_estimator.angles "
          "}\n"
          "  params: { view: front }")
      .build();
}

cv::Mat render_hand_model(const HandModel& model, const HandAngles& angles, const HandPose* pose,
                          const HandModelRenderParams& p) {
  Camera cam;
  HandPose at;
  if (p.view == "camera") {
    cam = Camera{525.0 * p.width / 640,
                 525.0 * p.width / 640,
                 (p.width - 1) / 2.0,
                 (p.height - 1) / 2.0,
                 p.width,
                 p.height};
    if (pose)
      at = *pose;
    else
      at = {palm_facing_camera(), {0, 0, 500}};
  } else {
    // Fixed palm: the whole hand (about 230 mm with the fingers) fills the image height.
    const double f = std::min(p.width, p.height) * 1.25;
    cam = Camera{f, f, (p.width - 1) / 2.0, (p.height - 1) / 2.0, p.width, p.height};
    const cv::Matx33d R = p.view == "side" ? rotate_camera_axes(palm_facing_camera(), 0, 75, 0)
                                           : palm_facing_camera();
    at = {R, {0, 40 * p.hand_scale, 330 * p.hand_scale}};
  }
  Buffers buf;
  buf.reset(cam);
  const Rasterizer ras(cam);
  for (const Capsule& c : model.capsules(angles, at, p.hand_scale, p.forearm))
    ras.draw(Primitive::capsule(c.a, c.b, c.r, c.label, 0), buf);
  cv::Mat img(cam.height, cam.width, CV_8UC3);
  for (int v = 0; v < cam.height; ++v) {
    const cv::Vec3b bg(static_cast<uint8_t>(70 + 40 * v / cam.height),
                       static_cast<uint8_t>(60 + 30 * v / cam.height), 50);
    for (int u = 0; u < cam.width; ++u) {
      const uint8_t l = buf.label.at<uint8_t>(v, u);
      if (!l) {
        img.at<cv::Vec3b>(v, u) = bg;
        continue;
      }
      const cv::Vec3f n = buf.normal.at<cv::Vec3f>(v, u);
      const float light =
          0.35f + 0.65f * std::max(0.0f, -(0.3f * n[0] + 0.45f * n[1] + 0.84f * n[2]));
      // Fingers in a lighter tone than the palm, as the thesis' simulation draws segments.
      const cv::Vec3f base = l == kLabelPalm || l == kLabelForearm ? cv::Vec3f(150, 175, 215)
                                                                   : cv::Vec3f(175, 200, 235);
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uint8_t>(base[0] * light),
                                          cv::saturate_cast<uint8_t>(base[1] * light),
                                          cv::saturate_cast<uint8_t>(base[2] * light));
    }
  }
  const HandSkeleton sk = model.skeleton(angles, at, p.hand_scale);
  for (int f = 0; f < kFingers; ++f) {
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d q = cam.project(sk.joints[f][k]);
      cv::circle(img, q, std::max(2, p.width / 160),
                 k == 3 ? cv::Scalar(40, 40, 220) : cv::Scalar(40, 160, 40), -1, cv::LINE_AA);
    }
  }
  cv::circle(img, cam.project(sk.palm_center), std::max(3, p.width / 110), cv::Scalar(220, 80, 40),
             -1, cv::LINE_AA);
  return img;
}

void HandModelRender::process(ProcessContext& ctx) {
  const HandAngles& angles = ctx.require<HandAngles>("angles");
  const HandPose* pose = ctx.get<HandPose>("pose");
  ctx.emit("image", render_hand_model(model_, angles, pose, p_));
}

HF_REGISTER_NODE(HandModelRender)

}  // namespace hf::synth
