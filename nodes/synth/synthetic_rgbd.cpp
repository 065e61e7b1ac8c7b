#include "nodes/synth/synthetic_rgbd.hpp"

#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/synth/sensor_params.hpp"

namespace hf::synth {

NodeSpec SyntheticRgbd::spec() {
  SpecBuilder<SyntheticRgbd> b("synthetic_rgbd", "synth");
  b.summary(
       "Kinect-like 640x480 colour + registered depth (mm, 0 = no reading) of a posable hand, "
       "with ground truth; depth noise grows with distance, holes at occluding edges and in "
       "the projector shadow, 1/8 px disparity quantisation.")
      .reference(
          "001_... (Lack 2014) Sec. 3.1.2, Table 3.1 (hand model), Sec. 4 (Kinect), "
          "Figs. 5.5-5.8 and Table 5.1 (sequences); 000_... Fig. 6 (palm_pose)")
      .output<cv::Mat>("color", "8UC3 BGR colour image", {"8UC3"})
      .output<cv::Mat>("depth", "16UC1 depth in millimetres registered to colour, 0 = no reading",
                       {"16UC1"})
      .output<cv::Mat>("mask", "8UC1 true hand silhouette (255 = hand or forearm)", {"8UC1"})
      .output<GroundTruth>("truth", "ground truth: joints, angles, visibility, pose");
  add_sensor_params<SpecBuilder<SyntheticRgbd>, Params>(b, SensorKind::rgbd, 3);
  return b.param(&Params::user, "user", "render the person (torso, head) behind the hand")
      .choice(
          &Params::depth_noise, "depth_noise",
          "depth sensor model: kinect (Kinect v1: disparity steps, edge dropouts) or sr305 (the "
          "real Intel SR305 frames' holes, flying pixels and noise; nodes/synth/sr305_depth.hpp)",
          {"kinect", "sr305"})
      .param(&Params::depth_noise_scale, "depth_noise_scale",
             "scales the depth noise sigma (1 = the sensor's)", 0, 10)
      .param(&Params::min_range_mm, "min_range_mm",
             "no depth nearer than this (Kinect v1: 600, near mode: 400)", 0, 10000)
      .param(&Params::max_range_mm, "max_range_mm", "no depth farther than this", 100, 20000)
      .example(
          "- id: kinect\n  type: synthetic_rgbd\n  params: { sequence: occlusion_1, repeat: 5, "
          "seed: 3 }")
      .check([](const Params& p) {
        return rules::not_above("min_range_mm", p.min_range_mm, "max_range_mm", p.max_range_mm);
      })
      .build();
}

SyntheticRgbd::SyntheticRgbd(const Params& p) : p_(p) {
  SequenceOptions o;
  o.name = p.sequence;
  o.seed = p.seed;
  o.repeat = p.repeat;
  o.frames = p.frames;
  o.fps = p.fps;
  frames_ = Sequence(o).frames();
}

void SyntheticRgbd::open(const NodeEnv&) {
  if (!sensor_) sensor_ = std::make_unique<RgbdSensor>(p_);
}

void SyntheticRgbd::process(ProcessContext& ctx) {
  if (next_ >= frames_) return ctx.end_of_stream();
  SensorFrame f = sensor_->render(next_);
  ctx.set_media_time(next_ / p_.fps);
  ctx.emit("color", std::move(f.color));
  ctx.emit("depth", std::move(f.depth));
  ctx.emit("mask", std::move(f.mask));
  ctx.emit("truth", std::move(f.truth));
  ++next_;
}

HF_REGISTER_NODE(SyntheticRgbd)

}  // namespace hf::synth
