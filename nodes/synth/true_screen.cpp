#include "nodes/synth/true_screen.hpp"

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/synth/ground_truth.hpp"

namespace hf::synth {

NodeSpec TrueScreen::spec() {
  return SpecBuilder<TrueScreen>("true_screen", "synth")
      .summary(
          "The synthetic world's true screen corners as a screen region (diagnostic stand-in "
          "for the screen chain).")
      .reference("the synthetic egocentric world's ground truth (synthetic_egocentric)")
      .input<GroundTruth>("truth", "the frame's ground truth")
      .input<cv::Mat>("image", "the frame (for its size)")
      .output<ScreenQuad>("quad", "the lit display's corners; empty when none is in view")
      .parallel()
      .example(
          "- id: refined\n  type: true_screen\n  inputs: { truth: camera.truth, image: "
          "camera.frame }")
      .build();
}

void TrueScreen::process(ProcessContext& ctx) {
  const auto& t = ctx.require<GroundTruth>("truth");
  if (!t.egocentric || !t.screen_visible) return;
  ScreenQuad q;
  for (int i = 0; i < 4; ++i) q.corners[i] = cv::Point2f(t.screen_corners[i]);
  q.image_size = require_mat(ctx, "image").size();
  q.score = 1;
  ctx.emit("quad", std::move(q));
}

HF_REGISTER_NODE(TrueScreen)

}  // namespace hf::synth
