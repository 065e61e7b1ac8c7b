// Rules between parameters, for a spec's check hook (SpecBuilder::check): each returns the
// parameter that is wrong and why, or nullopt. Validation reports the issue at that parameter's
// file:line:col (or its --set), as a graph error (exit 2), before anything runs.
//
//   .check([](const Params& p) { return rules::not_above("low", p.low, "high", p.high); })
//   .check([](const Params& p) { return rules::odd("aperture", p.aperture); })
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/node.hpp"

namespace hf::rules {

// `lo` must not exceed `hi` (a min/max pair, Canny's thresholds); the issue is on `lo_name`.
inline std::optional<ParamIssue> not_above(const char* lo_name, double lo, const char* hi_name,
                                           double hi) {
  if (lo <= hi) return std::nullopt;
  std::string hi_text = std::to_string(hi);
  hi_text.erase(hi_text.find_last_not_of('0') + 1);
  if (!hi_text.empty() && hi_text.back() == '.') hi_text.pop_back();
  return ParamIssue{lo_name, std::string("must not exceed '") + hi_name + "' (" + hi_text + ")"};
}

// An odd size, as OpenCV's Gaussian and median kernels and Sobel apertures require. With
// `off_below_2`, 0 and 1 mean "none" and are allowed too.
inline std::optional<ParamIssue> odd(const char* name, int64_t v, bool off_below_2 = false) {
  if (v % 2 != 0 || (off_below_2 && v < 2)) return std::nullopt;
  return ParamIssue{name, off_below_2 ? "must be odd (0 or 1: none)" : "must be odd"};
}

}  // namespace hf::rules
