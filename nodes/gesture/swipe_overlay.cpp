#include "nodes/gesture/swipe_overlay.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/gesture/gesture_types.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec SwipeOverlay::spec() {
  return SpecBuilder<SwipeOverlay>("swipe_overlay", "gesture")
      .summary("Draws the screen region, the fingertip and the last swipe command.")
      .reference("002_... (ESP32 first-person system), Fig. 12-13")
      .input<cv::Mat>("image", "8UC3 frame", {"8UC3"})
      .optional_input<ScreenQuad>("region", "the region / corners")
      .optional_input<Fingertip>("tip", "the fingertip")
      .optional_input<SwipeEvent>("event", "swipe events")
      .output<cv::Mat>("image", "8UC3 overlay", {"8UC3"})
      .takes("image")
      .param(&Params::show_s, "show_s", "how long a command stays on screen (s)", 0, 100)
      .param(&Params::thickness, "thickness", "line thickness (px)", 1, 20)
      .example(
          "- id: overlay\n  type: swipe_overlay\n"
          "  inputs: { image: camera.frame, region: roi.region, tip: tip.tip, event: swipe.event }")
      .build();
}

void SwipeOverlay::process(ProcessContext& ctx) {
  cv::Mat out = writable_mat(ctx, "image", CV_8UC3);  // no copy where the graph allows it
  const double t = ctx.timestamp().media_time_s;
  if (const auto* r = ctx.get<ScreenQuad>("region")) {
    static const char* kNames[4] = {"TL", "TR", "BR", "BL"};
    for (int i = 0; i < 4; ++i) {
      cv::line(out, r->corners[i], r->corners[(i + 1) % 4], {0, 255, 0}, p_.thickness, cv::LINE_AA);
      cv::circle(out, r->corners[i], 5, {0, 0, 255}, p_.thickness, cv::LINE_AA);
      cv::putText(out, kNames[i], r->corners[i] + cv::Point2f(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  {0, 0, 255}, 1, cv::LINE_AA);
    }
  }
  if (const auto* tip = ctx.get<Fingertip>("tip"))
    cv::circle(out, tip->point, 7, {255, 0, 255}, p_.thickness, cv::LINE_AA);
  if (const auto* e = ctx.get<SwipeEvent>("event")) {
    label_ = "swipe " + e->direction;
    label_t_ = t;
    cv::arrowedLine(out, e->start, e->end, {0, 255, 255}, p_.thickness + 1, cv::LINE_AA);
  }
  if (!label_.empty() && t - label_t_ <= p_.show_s)
    cv::putText(out, label_, {20, 40}, cv::FONT_HERSHEY_SIMPLEX, 1.2, {0, 255, 255}, 3,
                cv::LINE_AA);
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(SwipeOverlay)

}  // namespace hf::nodes
