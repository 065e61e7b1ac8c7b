// CLI commands of the synthetic world: `handflow render-dataset` and `handflow synth-realism`.
#include <iostream>

#include "core/cli.hpp"
#include "nodes/synth/realism.hpp"
#include "nodes/synth/render_dataset.hpp"

namespace hf::synth {
namespace {

HF_REGISTER_COMMAND(
    "render-dataset",
    "render-dataset SENSOR SEQUENCE DIR [--frames N] [--seed S] [--repeat R] [--clutter C] "
    "[--display D] [--format png|fakenect]",
    "write a synthetic sequence as PNG frames (16-bit depth), or for rgbd a fakenect recording, "
    "plus one ground-truth JSON line per frame",
    render_dataset)

HF_REGISTER_COMMAND("synth-realism",
                    "synth-realism [--data DIR] [--frames N] [--seed S] [--clutter C]",
                    "how skin-like real and synthetic frames are: hand/background pixels inside "
                    "the YCbCr skin range",
                    [](const std::vector<std::string>& args) {
                      return realism_report(args, std::cout);
                    })

}  // namespace
}  // namespace hf::synth
