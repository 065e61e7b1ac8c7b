// The parameters every synthetic sensor node shares, declared once for the three specs.
#pragma once

#include <string>
#include <vector>

#include "core/node.hpp"
#include "nodes/synth/sequences.hpp"

namespace hf::synth {

template <class Builder, class P>
Builder& add_sensor_params(Builder& b, SensorKind kind, double default_noise) {
  const std::string noise_doc = "colour sensor noise, sigma in grey levels (default " +
                                std::to_string(static_cast<int>(default_noise)) + ")";
  b.choice(&P::sequence, "sequence", "scripted motion (see the node's header comment)",
           sequence_names(kind));
  b.param(&P::seed, "seed", "random seed: scene, person variation, noise (same seed, same frames)",
          0, 1e15)
      .param(&P::repeat, "repeat", "repetitions of the script, each varied in timing and pose", 1,
             1000)
      .param(&P::frames, "frames", "frames to emit (0 = the sequence's length; more hold its end)",
             0, 1e9)
      .param(&P::fps, "fps", "frame rate; media time is frame / fps", 1, 240)
      .param(
          &P::clutter, "clutter",
          "how skin-like the background is: 0 plain, 0.5 default (as hard as real images), 1 hard",
          0, 1)
      .param(&P::hand_scale, "hand_scale",
             "hand size (1 = palm 85x89 mm, palm centre to middle tip 101 mm)", 0.5, 1.5)
      .param(&P::skin_tone, "skin_tone", "0 light .. 1 dark; -1 = a random tone per repetition", -1,
             1)
      .param(&P::forearm, "forearm", "render the forearm")
      .param(&P::color_noise, "color_noise", noise_doc, 0, 50)
      .param(&P::motion_blur, "motion_blur",
             "exposure as a fraction of the frame time for motion blur (0 = none)", 0, 1);
  return b;
}

}  // namespace hf::synth
