#include "nodes/fingertip/one_euro_filter.hpp"

#include <cmath>

#include "core/registry.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec OneEuroFilter::spec() {
  return SpecBuilder<OneEuroFilter>("one_euro_filter", "fingertip")
      .summary("One-Euro filter of the fingertip: steady when still, little lag when fast.")
      .reference("002_... (ESP32 first-person system), Sec. II-F; Casiez et al., CHI 2012")
      .input<Fingertip>("tip", "the measured fingertip")
      .output<Fingertip>("tip", "the smoothed fingertip")
      .param(&Params::min_cutoff, "min_cutoff", "cutoff at rest (Hz)", 0.001, 1000)
      .param(&Params::beta, "beta", "cutoff increase per px/s of speed", 0, 100)
      .param(&Params::d_cutoff, "d_cutoff", "cutoff of the speed estimate (Hz)", 0.001, 1000)
      .param(&Params::max_gap_s, "max_gap_s", "restart after a gap this long (s)", 0, 1000)
      .example(
          "- id: tip\n  type: one_euro_filter\n  inputs: { tip: tip_raw.tip }\n"
          "  params: { min_cutoff: 1.5, beta: 0.02 }")
      .build();
}

void OneEuroFilter::process(ProcessContext& ctx) {
  const auto* in = ctx.get<Fingertip>("tip");
  if (!in) return;
  const double t = ctx.timestamp().media_time_s;
  const cv::Point2d z(in->point.x, in->point.y);
  const double dt = t - last_t_;
  if (!have_ || dt <= 0 || dt > p_.max_gap_s) {
    x_ = z;
    dx_ = {0, 0};
    have_ = true;
  } else {
    auto alpha = [dt](double fc) { return 1.0 / (1.0 + 1.0 / (2 * CV_PI * fc * dt)); };
    const double ad = alpha(p_.d_cutoff);
    dx_ = ad * ((z - x_) / dt) + (1 - ad) * dx_;
    const double a = alpha(p_.min_cutoff + p_.beta * std::hypot(dx_.x, dx_.y));
    x_ = a * z + (1 - a) * x_;
  }
  last_t_ = t;
  Fingertip out = *in;
  out.point = cv::Point2f(static_cast<float>(x_.x), static_cast<float>(x_.y));
  ctx.emit("tip", out);
}

HF_REGISTER_NODE(OneEuroFilter)

}  // namespace hf::nodes
