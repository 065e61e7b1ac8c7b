// `handflow bench --plot FILE.svg`: one latency histogram per node, on a shared logarithmic time
// axis, with its p50 and p99 marked. Plain SVG, no dependency: opens in any browser.
#pragma once

#include <string>

#include "core/profiler.hpp"

namespace hf {

std::string latency_svg(const RunReport& r);

}  // namespace hf
