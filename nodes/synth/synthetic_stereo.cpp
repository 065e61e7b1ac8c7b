#include "nodes/synth/synthetic_stereo.hpp"

#include "core/registry.hpp"
#include "nodes/synth/sensor_params.hpp"

namespace hf::synth {

NodeSpec SyntheticStereo::spec() {
  SpecBuilder<SyntheticStereo> b("synthetic_stereo", "synth");
  b.summary(
       "Left/right 640x480 colour of a posable hand from a calibrated stereo rig with lens "
       "distortion (baseline default 60 mm), with ground truth in both views; can write the "
       "rig's true calibration (OpenCV YAML).")
      .reference(
          "000_... (Ng, Tan, Wong) Sec. III-A (calibration, rectification), Fig. 6 "
          "(palm at 300/400 mm); hand model: 001_... Sec. 3.1.2")
      .output<cv::Mat>("left", "8UC3 BGR left image (distorted)", {"8UC3"})
      .output<cv::Mat>("right", "8UC3 BGR right image (distorted)", {"8UC3"})
      .output<cv::Mat>("mask", "8UC1 true hand silhouette in the left image", {"8UC1"})
      .output<cv::Mat>("mask_right", "8UC1 true hand silhouette in the right image", {"8UC1"})
      .output<GroundTruth>("truth", "ground truth, 3D in the left camera frame, 2D in both views");
  add_sensor_params<SpecBuilder<SyntheticStereo>, Params>(b, SensorKind::stereo, 3);
  return b
      .param(&Params::baseline_mm, "baseline_mm", "distance between the camera centres", 10, 500)
      .param(&Params::distortion, "distortion", "scales the lens distortion (0 = ideal pinholes)",
             0, 2)
      .path(&Params::calibration_out, "calibration_out",
            "write the rig's true calibration here at open() (\"\" = don't)", PathRole::output)
      .example(
          "- id: stereo\n  type: synthetic_stereo\n  params: { sequence: palm_pose, "
          "calibration_out: stereo_rig.yml }")
      .build();
}

SyntheticStereo::SyntheticStereo(const Params& p) : p_(p) {
  SequenceOptions o;
  o.name = p.sequence;
  o.seed = p.seed;
  o.repeat = p.repeat;
  o.frames = p.frames;
  o.fps = p.fps;
  frames_ = Sequence(o).frames();
}

void SyntheticStereo::open(const NodeEnv& env) {
  if (!sensor_) sensor_ = std::make_unique<StereoSensor>(p_);
  if (!p_.calibration_out.empty()) {
    try {
      write_stereo_rig(sensor_->rig(), env.output_path(p_.calibration_out).string());
    } catch (const std::exception& e) {
      throw RuntimeError(e.what());
    }
  }
}

void SyntheticStereo::process(ProcessContext& ctx) {
  if (next_ >= frames_) return ctx.end_of_stream();
  SensorFrame f = sensor_->render(next_);
  ctx.set_media_time(next_ / p_.fps);
  ctx.emit("left", std::move(f.color));
  ctx.emit("right", std::move(f.right));
  ctx.emit("mask", std::move(f.mask));
  ctx.emit("mask_right", std::move(f.mask_right));
  ctx.emit("truth", std::move(f.truth));
  ++next_;
}

HF_REGISTER_NODE(SyntheticStereo)

}  // namespace hf::synth
