#include "core/bench_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace hf {
namespace {

constexpr double kWidth = 960, kLabel = 250, kRight = 20, kRow = 70, kTop = 40, kAxis = 40;

std::string xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string us_label(double us) {
  char b[32];
  if (us >= 1e6)
    std::snprintf(b, sizeof b, "%.3g s", us / 1e6);
  else if (us >= 1e3)
    std::snprintf(b, sizeof b, "%.3g ms", us / 1e3);
  else if (us >= 1)
    std::snprintf(b, sizeof b, "%.3g us", us);
  else
    std::snprintf(b, sizeof b, "%.3g ns", us * 1e3);
  return b;
}

}  // namespace

std::string latency_svg(const RunReport& r) {
  // The shared axis: whole decades around every node's bins (at least 1 us .. 10 us).
  double lo = 1e300, hi = 0;
  for (const auto& n : r.nodes)
    for (const auto& b : n.histogram) {
      lo = std::min(lo, std::max(b.lo_ns / 1e3, 0.01));
      hi = std::max(hi, b.hi_ns / 1e3);
    }
  if (hi <= 0) lo = 1, hi = 10;
  const double d0 = std::floor(std::log10(lo)), d1 = std::max(std::ceil(std::log10(hi)), d0 + 1);
  const double plot_w = kWidth - kLabel - kRight;
  auto x = [&](double us) {
    return kLabel + plot_w * (std::log10(std::max(us, 1e-3)) - d0) / (d1 - d0);
  };
  const double height = kTop + kRow * static_cast<double>(r.nodes.size()) + kAxis;
  std::ostringstream o;
  o.precision(5);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"10\" y=\"22\" font-size=\"15\">" << xml(r.graph) << ": per-node latency, "
    << r.frames << " frames, " << r.threads << " threads, " << std::round(r.fps * 10) / 10
    << " fps (red: p50, dashed: p99)</text>\n";
  for (double d = d0; d <= d1; ++d) {  // decade grid
    const double gx = x(std::pow(10, d));
    o << "<line x1=\"" << gx << "\" y1=\"" << kTop << "\" x2=\"" << gx << "\" y2=\""
      << height - kAxis << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << gx << "\" y=\"" << height - kAxis + 16 << "\" text-anchor=\"middle\">"
      << us_label(std::pow(10, d)) << "</text>\n";
  }
  for (size_t i = 0; i < r.nodes.size(); ++i) {
    const NodeReport& n = r.nodes[i];
    const double top = kTop + kRow * static_cast<double>(i), base = top + kRow - 12;
    uint64_t peak = 1;
    for (const auto& b : n.histogram) peak = std::max(peak, b.count);
    o << "<g><title>" << xml(n.id) << " (" << xml(n.type) << "): " << n.timed_calls
      << " timed calls, p50 " << n.p50_us << " us, p99 " << n.p99_us << " us, max " << n.max_us
      << " us</title>\n"
      << "<text x=\"10\" y=\"" << top + 24 << "\" font-weight=\"bold\">" << xml(n.id) << "</text>\n"
      << "<text x=\"10\" y=\"" << top + 40 << "\" fill=\"#555\">" << xml(n.type) << "</text>\n"
      << "<text x=\"10\" y=\"" << top + 56 << "\" fill=\"#555\">p50 " << us_label(n.p50_us)
      << ", p99 " << us_label(n.p99_us) << "</text>\n"
      << "<line x1=\"" << kLabel << "\" y1=\"" << base << "\" x2=\"" << kWidth - kRight
      << "\" y2=\"" << base << "\" stroke=\"#999\"/>\n";
    for (const auto& b : n.histogram) {
      const double x0 = x(std::max(b.lo_ns / 1e3, 0.01)), x1 = x(b.hi_ns / 1e3);
      const double h = (kRow - 18) * static_cast<double>(b.count) / static_cast<double>(peak);
      o << "<rect x=\"" << x0 << "\" y=\"" << base - h << "\" width=\"" << std::max(x1 - x0, 1.0)
        << "\" height=\"" << h << "\" fill=\"#4c78a8\"><title>" << us_label(b.lo_ns / 1e3) << " - "
        << us_label(b.hi_ns / 1e3) << ": " << b.count << "</title></rect>\n";
    }
    if (n.timed_calls) {
      o << "<line x1=\"" << x(n.p50_us) << "\" y1=\"" << top + 4 << "\" x2=\"" << x(n.p50_us)
        << "\" y2=\"" << base << "\" stroke=\"#d62728\" stroke-width=\"2\"/>\n"
        << "<line x1=\"" << x(n.p99_us) << "\" y1=\"" << top + 4 << "\" x2=\"" << x(n.p99_us)
        << "\" y2=\"" << base << "\" stroke=\"#d62728\" stroke-dasharray=\"4 3\"/>\n";
    }
    o << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace hf
