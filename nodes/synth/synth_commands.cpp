// CLI commands of the synthetic world: `handflow render-dataset` and `handflow synth-realism`.
#include <iostream>
#include <memory>

#include "core/command.hpp"
#include "nodes/synth/desk_world.hpp"
#include "nodes/synth/realism.hpp"
#include "nodes/synth/render_dataset.hpp"

namespace hf::synth {
namespace {

CommandAction define_render_dataset(CLI::App& app) {
  auto o = std::make_shared<RenderDatasetOptions>();
  app.add_option("SENSOR", o->sensor, "rgbd, stereo or egocentric")
      ->required()
      ->check(CLI::IsMember({"rgbd", "stereo", "egocentric"}));
  app.add_option("SEQUENCE", o->sequence, "the sensor's sequence (e.g. palm_pose, occlusion_1)")
      ->required();
  app.add_option("DIR", o->dir, "the folder to write")->required();
  app.add_option("--frames", o->frames, "frames to render (0: the sequence's length)")
      ->check(non_negative_integer());
  app.add_option("--seed", o->seed, "the world's seed (scene, lighting, hand)");
  app.add_option("--repeat", o->repeat, "play the sequence R times")->check(CLI::PositiveNumber);
  app.add_option("--clutter", o->clutter, "background clutter, 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_option("--display", o->display, "egocentric only: the display style")
      ->check(CLI::IsMember(display_styles()));
  app.add_option("--format", o->format,
                 "png (frames + truth.jsonl) or fakenect (rgbd only: a libfreenect recording)")
      ->check(CLI::IsMember({"png", "fakenect"}));
  app.footer(
      "Writes meta.json, the image folders (rgbd: color, depth 16-bit mm; stereo: left, right, "
      "calibration.yml; egocentric: frame), mask/ (the true silhouette) and truth.jsonl (one "
      "ground-truth object per frame). dataset_source replays such a folder.");
  return [o] { return write_dataset(*o); };
}

CommandAction define_realism(CLI::App& app, std::ostream& out) {
  auto o = std::make_shared<RealismOptions>();
  app.add_option("--data", o->data_dir, "the real data folder (default $HANDFLOW_DATA)");
  app.add_option("--frames", o->frames, "synthetic frames per sensor")
      ->check(non_negative_integer());
  app.add_option("--seed", o->seed, "the synthetic world's seed");
  app.add_option("--clutter", o->clutter, "background clutter, 0..1")->check(CLI::Range(0.0, 1.0));
  return [o, &out] {
    print_realism(measure_realism(*o), out);
    return 0;
  };
}

HF_REGISTER_COMMAND("render-dataset",
                    "write a synthetic sequence as PNG frames (16-bit depth), or for rgbd a "
                    "fakenect recording, plus one ground-truth JSON line per frame",
                    define_render_dataset)

HF_REGISTER_COMMAND("synth-realism",
                    "how skin-like real and synthetic frames are: hand/background pixels inside "
                    "the YCbCr skin range",
                    [](CLI::App& app) { return define_realism(app, std::cout); })

}  // namespace

int render_dataset(const std::vector<std::string>& args) {
  return run_with_args("render-dataset", define_render_dataset, args);
}

int realism_report(const std::vector<std::string>& args, std::ostream& out) {
  return run_with_args(
      "synth-realism", [&out](CLI::App& app) { return define_realism(app, out); }, args);
}

}  // namespace hf::synth
