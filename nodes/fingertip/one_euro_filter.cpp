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
      .example(
          "- id: tip\n  type: one_euro_filter\n  inputs: { tip: tip_raw.tip }\n"
          "  params: { min_cutoff: 1.5, beta: 0.02 }")
      .build();
}

void OneEuroFilter::process(ProcessContext& ctx) {
  const auto* in = ctx.get<Fingertip>("tip");
  if (!in) return;
  const cv::Point2d x =
      filter_.step(cv::Point2d(in->point.x, in->point.y), ctx.timestamp().media_time_s,
                   {p_.min_cutoff, p_.beta, p_.d_cutoff, p_.max_gap_s});
  Fingertip out = *in;
  out.point = cv::Point2f(static_cast<float>(x.x), static_cast<float>(x.y));
  ctx.emit("tip", out);
}

HF_REGISTER_NODE(OneEuroFilter)

}  // namespace hf::nodes
