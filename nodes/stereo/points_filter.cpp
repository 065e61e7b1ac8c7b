#include "nodes/stereo/points_filter.hpp"

#include <cmath>

#include "core/registry.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

NodeSpec PointsFilter::spec() {
  SpecBuilder<PointsFilter> b("points_filter", "stereo");
  b.summary(
       "One-Euro filters of the palm centre, middle tip and thumb tip in 3D: a steady pose when "
       "the hand is still, little lag when it moves.")
      .reference("Casiez et al., CHI 2012 (not in Ng, Tan, Wong: their pose is per frame)")
      .input<HandFeatures3D>("points", "the triangulated points (mm)")
      .output<HandFeatures3D>("points", "the smoothed points");
  return one_euro_params(b, "mm")
      .param(&Params::bypass, "bypass", "pass the points unchanged (the paper's per-frame pose)")
      .example(
          "- id: smooth\n  type: points_filter\n  inputs: { points: points.points }\n"
          "  params: { min_cutoff: 1.0, beta: 0.05 }")
      .build();
}

void PointsFilter::reset() {
  palm_.reset();
  middle_.reset();
  thumb_.reset();
}

void PointsFilter::process(ProcessContext& ctx) {
  const auto* in = ctx.get<HandFeatures3D>("points");
  if (!in) return;
  const auto finite = [](const cv::Point3d& q) {
    return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
  };
  // A point that is not finite would poison the filters' state: pass the frame as it is and
  // start again at the next one.
  if (!finite(in->palm) || !finite(in->middle) || !finite(in->thumb)) {
    reset();
    return ctx.emit("points", *in);
  }
  if (p_.bypass) return ctx.emit("points", *in);
  const double t = ctx.timestamp().media_time_s;
  const OneEuroSettings s{p_.min_cutoff, p_.beta, p_.d_cutoff, p_.max_gap_s};
  HandFeatures3D out = *in;
  out.palm = palm_.step(in->palm, t, s);
  out.middle = middle_.step(in->middle, t, s);
  out.thumb = thumb_.step(in->thumb, t, s);
  ctx.emit("points", out);
}

HF_REGISTER_NODE(PointsFilter)

}  // namespace hf::nodes
