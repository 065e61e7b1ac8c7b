#include "nodes/quality/reject_views.hpp"

#include "core/registry.hpp"
#include "nodes/calib/calib_types.hpp"
#include "nodes/quality/quality_types.hpp"

namespace hf::nodes {

NodeSpec RejectViews::spec() {
  return SpecBuilder<RejectViews>("reject_views", "quality")
      .summary("Marks chessboard views rejected by the blur/noise gates, with the gate's reason.")
      .reference("002_... (ESP32 first-person system), Sec. II-A, II-B")
      .input<ChessboardCorners>("corners", "the view's corners")
      .optional_input<FrameQuality>("blur", "blur gate verdict")
      .optional_input<FrameQuality>("noise", "noise gate verdict")
      .output<ChessboardCorners>("corners", "the view, unusable when a gate rejected it")
      .parallel()
      .example(
          "- id: cleaned\n  type: reject_views\n"
          "  inputs: { corners: corners.corners, blur: blur.quality, noise: noise.quality }")
      .build();
}

void RejectViews::process(ProcessContext& ctx) {
  const auto* in = ctx.get<ChessboardCorners>("corners");
  if (!in) return;
  ChessboardCorners out = *in;
  for (const char* port : {"blur", "noise"}) {
    const auto* q = ctx.get<FrameQuality>(port);
    if (out.usable() && q && !q->accepted) out.reason = q->reason;
  }
  ctx.emit("corners", std::move(out));
}

HF_REGISTER_NODE(RejectViews)

}  // namespace hf::nodes
