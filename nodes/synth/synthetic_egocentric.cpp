#include "nodes/synth/synthetic_egocentric.hpp"

#include "core/registry.hpp"
#include "nodes/synth/desk_world.hpp"
#include "nodes/synth/sensor_params.hpp"

namespace hf::synth {

NodeSpec SyntheticEgocentric::spec() {
  SpecBuilder<SyntheticEgocentric> b("synthetic_egocentric", "synth");
  b.summary(
       "800x600 head-mounted view of a desk with a laptop, a desk monitor or a TV (dark or bright "
       "content, glare, thin bezel, other screens and frames around) and a pointing index finger "
       "performing swipes, with the lit display's corners and the gesture label as ground truth.")
      .reference(
          "002_... (spatial constraint-based hand detection in first-person view), "
          "Secs. II-C..F, III-D")
      .output<cv::Mat>("frame", "8UC3 BGR frame", {"8UC3"})
      .output<cv::Mat>("mask", "8UC1 true hand silhouette (255 = hand or forearm)", {"8UC1"})
      .output<GroundTruth>(
          "truth",
          "ground truth: lit display and bezel corners (or no screen), gesture, hand "
          "joints");
  add_sensor_params<SpecBuilder<SyntheticEgocentric>, Params>(b, SensorKind::egocentric, 4);
  return b
      .param(&Params::distortion, "distortion", "scales the lens distortion (0 = ideal pinhole)", 0,
             3)
      .param(&Params::head_motion, "head_motion", "scales the head sway (1 = about +-1 degree)", 0,
             5)
      .choice(&Params::display, "display",
              "the primary display: laptop, monitor (on the desk), tv (across the room), random "
              "(one of laptop, monitor, tv, none per seed) or none (no lit display in view)",
              display_styles())
      .choice(&Params::wallpaper, "wallpaper",
              "the primary display's content: random (per seed, mostly dark), dark or bright",
              wallpaper_kinds())
      .example(
          "- id: glasses\n  type: synthetic_egocentric\n  params: { sequence: gestures, repeat: 3, "
          "display: laptop }")
      .build();
}

SyntheticEgocentric::SyntheticEgocentric(const Params& p) : p_(p) {
  SequenceOptions o;
  o.name = p.sequence;
  o.seed = p.seed;
  o.repeat = p.repeat;
  o.frames = p.frames;
  o.fps = p.fps;
  frames_ = Sequence(o).frames();
}

void SyntheticEgocentric::open(const NodeEnv&) {
  if (!sensor_) sensor_ = std::make_unique<EgocentricSensor>(p_);
}

void SyntheticEgocentric::process(ProcessContext& ctx) {
  if (next_ >= frames_) return ctx.end_of_stream();
  SensorFrame f = sensor_->render(next_);
  ctx.set_media_time(next_ / p_.fps);
  ctx.emit("frame", std::move(f.color));
  ctx.emit("mask", std::move(f.mask));
  ctx.emit("truth", std::move(f.truth));
  ++next_;
}

HF_REGISTER_NODE(SyntheticEgocentric)

}  // namespace hf::synth
