// The One-Euro filter (Casiez, Roussel, Vogel, CHI 2012) of one point, 2D or 3D: a first-order
// low-pass whose cutoff rises with the speed, fc = min_cutoff + beta |dx/dt| (the derivative
// itself low-passed at d_cutoff), alpha = 1 / (1 + tau / dt), tau = 1 / (2 pi fc). The first
// measurement, a non-increasing time or a gap longer than max_gap_s restarts it there.
// Used by one_euro_filter (the fingertip) and points_filter (the stereo AR system's 3D points).
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct OneEuroSettings {
  double min_cutoff = 1.5, beta = 0.02, d_cutoff = 1.0, max_gap_s = 0.3;
};

template <class Point>
class OneEuro {
 public:
  // The filtered value after measurement z at media time t (s).
  Point step(const Point& z, double t, const OneEuroSettings& s) {
    const double dt = t - last_t_;
    last_t_ = t;
    if (!have_ || dt <= 0 || dt > s.max_gap_s) {
      x_ = z;
      dx_ = Point();
      have_ = true;
      return x_;
    }
    const auto alpha = [dt](double fc) { return 1.0 / (1.0 + 1.0 / (2 * CV_PI * fc * dt)); };
    const double ad = alpha(s.d_cutoff);
    dx_ = ad * ((z - x_) * (1.0 / dt)) + (1 - ad) * dx_;
    const double a = alpha(s.min_cutoff + s.beta * cv::norm(dx_));
    x_ = a * z + (1 - a) * x_;
    return x_;
  }
  void reset() { have_ = false; }

 private:
  bool have_ = false;
  double last_t_ = 0;
  Point x_, dx_;
};

// The four settings as parameters of a node whose Params has fields named like OneEuroSettings';
// `unit`: what the speed is measured in ("px", "mm").
template <class N>
SpecBuilder<N>& one_euro_params(SpecBuilder<N>& b, const std::string& unit) {
  using P = typename N::Params;
  return b.param(&P::min_cutoff, "min_cutoff", "cutoff at rest (Hz)", 0.001, 1000)
      .param(&P::beta, "beta", "cutoff increase per " + unit + "/s of speed", 0, 100)
      .param(&P::d_cutoff, "d_cutoff", "cutoff of the speed estimate (Hz)", 0.001, 1000)
      .param(&P::max_gap_s, "max_gap_s", "restart after a gap this long (s)", 0, 1000);
}

}  // namespace hf::nodes
