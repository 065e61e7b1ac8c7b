#include "nodes/screen/screen_region.hpp"

#include <cmath>

#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec ScreenRegion::spec() {
  return SpecBuilder<ScreenRegion>("screen_region", "screen")
      .summary(
          "The region of interest: the screen corners smoothed over frames (EMA), held "
          "briefly when missing, empty when the screen is gone.")
      .reference("002_... (ESP32 first-person system), Sec. II-D")
      .input<ScreenQuad>("quad", "this frame's corners (empty = none found)")
      .output<ScreenQuad>("region", "smoothed corners; empty = no region")
      .param(&Params::alpha, "alpha", "EMA weight of the new corners", 0.001, 1)
      .param(&Params::jump_frac, "jump_frac",
             "a corner moving more than this fraction of the width is a jump", 0, 10)
      .param(&Params::confirm_frames, "confirm_frames",
             "frames in a row a jumped quadrilateral must persist to be adopted", 1, 1000)
      .param(&Params::hold_frames, "hold_frames", "frames the region is kept without a detection",
             0, 100000)
      .example(
          "- id: roi\n  type: screen_region\n  inputs: { quad: refined.quad }\n"
          "  params: { alpha: 0.25, hold_frames: 15 }")
      .build();
}

void ScreenRegion::reset() {
  have_ = false;
  missing_ = jumps_ = 0;
}

void ScreenRegion::process(ProcessContext& ctx) {
  const auto* q = ctx.get<ScreenQuad>("quad");
  if (q) {
    missing_ = 0;
    size_ = q->image_size;
    double jump = 0;
    for (int i = 0; i < 4 && have_; ++i)
      jump = std::max(jump, cv::norm(q->corners[i] - smooth_[i]));
    ScreenQuad cur;
    cur.corners = smooth_;
    const bool jumped = have_ && jump > p_.jump_frac * cur.width();
    if (!have_ || (jumped && ++jumps_ >= p_.confirm_frames)) {
      smooth_ = q->corners;
      have_ = true;
      jumps_ = 0;
    } else if (!jumped) {
      jumps_ = 0;
      const float a = static_cast<float>(p_.alpha);
      for (int i = 0; i < 4; ++i) smooth_[i] = (1 - a) * smooth_[i] + a * q->corners[i];
    }
  } else if (have_ && ++missing_ > p_.hold_frames) {
    have_ = false;
  }
  if (!have_) return;
  ScreenQuad out;
  out.corners = smooth_;
  out.image_size = size_;
  out.score = q ? q->score : 0;
  ctx.emit("region", std::move(out));
}

HF_REGISTER_NODE(ScreenRegion)

}  // namespace hf::nodes
