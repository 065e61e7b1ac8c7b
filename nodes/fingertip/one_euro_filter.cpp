#include "nodes/fingertip/one_euro_filter.hpp"

#include "core/registry.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec OneEuroFilter::spec() {
  SpecBuilder<OneEuroFilter> b("one_euro_filter", "fingertip");
  b.summary("One-Euro filter of the fingertip: steady when still, little lag when fast.")
      .reference("002_... (ESP32 first-person system), Sec. II-F; Casiez et al., CHI 2012")
      .input<Fingertip>("tip", "the measured fingertip")
      .output<Fingertip>("tip", "the smoothed fingertip");
  return one_euro_params(b, "px")
      .param(&Params::max_jump_px, "max_jump_px",
             "a measurement this far from the last output is held a frame: confirmed by the "
             "next one it restarts the filter, else it is dropped (px; 0 = off)",
             0, 1e6)
      .example(
          "- id: tip\n  type: one_euro_filter\n  inputs: { tip: tip_raw.tip }\n"
          "  params: { min_cutoff: 1.5, beta: 0.02 }")
      .build();
}

void OneEuroFilter::process(ProcessContext& ctx) {
  const auto* in = ctx.get<Fingertip>("tip");
  if (!in) return;
  const cv::Point2d z(in->point.x, in->point.y);
  if (p_.max_jump_px > 0 && have_last_) {
    const bool held = have_held_;
    have_held_ = false;
    if (held && cv::norm(z - held_) <= p_.max_jump_px) {
      filter_.reset();  // the jump is confirmed: a new track
    } else if (cv::norm(z - last_) > p_.max_jump_px) {
      held_ = z;  // a jump (or a second one): wait for the next measurement
      have_held_ = true;
      return;
    }  // else back near the track: a held measurement was a one-frame outlier
  }
  const cv::Point2d x = filter_.step(z, ctx.timestamp().media_time_s,
                                     {p_.min_cutoff, p_.beta, p_.d_cutoff, p_.max_gap_s});
  last_ = x;
  have_last_ = true;
  Fingertip out = *in;
  out.point = cv::Point2f(static_cast<float>(x.x), static_cast<float>(x.y));
  ctx.emit("tip", out);
}

HF_REGISTER_NODE(OneEuroFilter)

}  // namespace hf::nodes
