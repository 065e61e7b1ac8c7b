#include "core/profiler.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace hf {

int Histogram::bucket(int64_t ns) {
  if (ns < kSub) return ns < 0 ? 0 : static_cast<int>(ns);
  const int e = 63 - std::countl_zero(static_cast<uint64_t>(ns));  // >= 6
  const int shift = e - 6;
  const int b = kSub + shift * kSub + static_cast<int>((ns >> shift) - kSub);
  return b < kBuckets ? b : kBuckets - 1;
}

int64_t Histogram::bucket_value(int b) {
  if (b < kSub) return b;
  const int shift = (b - kSub) / kSub;
  const int64_t sub = (b - kSub) % kSub + kSub;
  return (sub << shift) + ((int64_t{1} << shift) >> 1);  // middle of the bucket
}

void Histogram::add(int64_t ns) {
  counts_[bucket(ns)].fetch_add(1, std::memory_order_relaxed);
  int64_t m = max_.load(std::memory_order_relaxed);
  while (ns > m && !max_.compare_exchange_weak(m, ns, std::memory_order_relaxed)) {
  }
}

void Histogram::add_exclusive(int64_t ns) {
  auto& c = counts_[bucket(ns)];
  c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  if (ns > max_.load(std::memory_order_relaxed)) max_.store(ns, std::memory_order_relaxed);
}

uint64_t Histogram::count() const {
  uint64_t n = 0;
  for (const auto& c : counts_) n += c.load(std::memory_order_relaxed);
  return n;
}

int64_t Histogram::percentile(double q) const {
  const uint64_t n = count();
  if (n == 0) return 0;
  const uint64_t rank = static_cast<uint64_t>(q * static_cast<double>(n - 1)) + 1;
  uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += counts_[b].load(std::memory_order_relaxed);
    if (seen >= rank) return std::min(bucket_value(b), max());
  }
  return max();
}

std::vector<Histogram::Bin> Histogram::bins() const {
  constexpr int kGroup = kSub / 8;  // sub-buckets per bin
  std::vector<Bin> out;
  auto add = [&](int64_t lo, int64_t hi, uint64_t n) {
    if (n) out.push_back({lo, hi, n});
  };
  uint64_t small = 0;
  for (int b = 0; b < kSub; ++b) small += counts_[b].load(std::memory_order_relaxed);
  add(0, kSub, small);
  for (int first = kSub; first < kBuckets; first += kGroup) {
    uint64_t n = 0;
    for (int b = first; b < first + kGroup; ++b) n += counts_[b].load(std::memory_order_relaxed);
    const int shift = (first - kSub) / kSub;
    const int64_t sub = (first - kSub) % kSub + kSub;
    add(sub << shift, (sub + kGroup) << shift, n);
  }
  return out;
}

namespace {

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The profiler reads the clock twice per node call. On virtual machines clock_gettime can cost
// 30 ns or more (kvm-clock), so where the TSC is invariant we read it directly and scale it to
// steady-clock nanoseconds, calibrated once over 2 ms.
struct TscClock {
  bool usable = false;
  int64_t ns0 = 0;
  uint64_t tsc0 = 0;
  double ns_per_tick = 0;

  TscClock() {
#if defined(__x86_64__)
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    bool constant = false, nonstop = false;
    while (std::getline(in, line) && line.rfind("flags", 0) != 0) {
    }
    constant = line.find(" constant_tsc") != std::string::npos;
    nonstop = line.find(" nonstop_tsc") != std::string::npos;
    if (!constant || !nonstop) return;
    ns0 = steady_ns();
    tsc0 = __builtin_ia32_rdtsc();
    int64_t ns1 = ns0;
    while (ns1 - ns0 < 2'000'000) ns1 = steady_ns();
    const uint64_t tsc1 = __builtin_ia32_rdtsc();
    if (tsc1 <= tsc0) return;
    ns_per_tick = static_cast<double>(ns1 - ns0) / static_cast<double>(tsc1 - tsc0);
    usable = ns_per_tick > 0.01 && ns_per_tick < 10;
#endif
  }
};

const TscClock& tsc_clock() {
  static const TscClock c;
  return c;
}

}  // namespace

int64_t now_ns() {
#if defined(__x86_64__)
  static const TscClock& c = tsc_clock();
  if (c.usable)
    return c.ns0 + static_cast<int64_t>(static_cast<double>(__builtin_ia32_rdtsc() - c.tsc0) *
                                        c.ns_per_tick);
#endif
  return steady_ns();
}

namespace {
double status_mb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = key;
  while (std::getline(in, line))
    if (line.compare(0, k.size(), k) == 0) return std::stod(line.substr(k.size() + 1)) / 1024.0;
  return 0;
}
}  // namespace

double peak_rss_mb() {
  return status_mb("VmHWM");
}
double current_rss_mb() {
  return status_mb("VmRSS");
}

void Tracer::record(int track, const TraceEvent& e) {
  std::lock_guard lock(mu_);
  events_.emplace_back(track, e);
}

void Tracer::write(const std::filesystem::path& path, const std::string& graph,
                   const std::vector<NodeName>& nodes, int64_t origin_ns) const {
  std::lock_guard lock(mu_);
  constexpr int kCaptureTrack = 1000;  // tracks from 1000 are live capture threads
  auto us = [&](int64_t ns) { return (ns - origin_ns) / 1000.0; };
  nlohmann::json events = nlohmann::json::array();
  events.push_back({{"name", "process_name"},
                    {"ph", "M"},
                    {"pid", 1},
                    {"args", {{"name", "handflow: " + graph}}}});
  std::map<int, bool> tracks;
  // frame -> its slices (track, event) on the worker tracks, for the flows and the counter
  std::map<int64_t, std::vector<std::pair<int, const TraceEvent*>>> frames;
  for (const auto& [track, e] : events_) {
    tracks[track] = true;
    events.push_back({{"name", nodes[e.node].id},
                      {"cat", nodes[e.node].type},
                      {"ph", "X"},
                      {"pid", 1},
                      {"tid", track},
                      {"ts", us(e.start_ns)},
                      {"dur", (e.end_ns - e.start_ns) / 1000.0},
                      {"args", {{"frame", e.frame}, {"type", nodes[e.node].type}}}});
    if (track < kCaptureTrack) frames[e.frame].emplace_back(track, &e);
  }
  for (const auto& [track, _] : tracks)
    events.push_back(
        {{"name", "thread_name"},
         {"ph", "M"},
         {"pid", 1},
         {"tid", track},
         {"args",
          {{"name", track < kCaptureTrack ? "worker " + std::to_string(track)
                                          : "capture " + std::to_string(track - kCaptureTrack)}}}});
  // Flow arrows: start at the frame's first slice, a step at each later one, finish at the last.
  std::vector<std::pair<int64_t, int>> changes;  // (time, +1 | -1) for the in-flight counter
  for (auto& [frame, slices] : frames) {
    std::sort(slices.begin(), slices.end(),
              [](const auto& a, const auto& b) { return a.second->start_ns < b.second->start_ns; });
    int64_t last_end = 0;
    for (size_t i = 0; i < slices.size(); ++i) {
      const auto& [track, e] = slices[i];
      last_end = std::max(last_end, e->end_ns);
      if (slices.size() < 2) break;
      const char* ph = i == 0 ? "s" : i + 1 == slices.size() ? "f" : "t";
      nlohmann::json f = {{"name", "frame"},      {"cat", "frame"}, {"ph", ph},
                          {"id", frame},          {"pid", 1},       {"tid", track},
                          {"ts", us(e->start_ns)}};
      if (i > 0) f["bp"] = "e";  // bind to the enclosing slice
      events.push_back(std::move(f));
    }
    changes.emplace_back(slices.front().second->start_ns, +1);
    changes.emplace_back(last_end, -1);
  }
  std::sort(changes.begin(), changes.end());
  int in_flight = 0;
  for (size_t i = 0; i < changes.size(); ++i) {
    in_flight += changes[i].second;
    if (i + 1 < changes.size() && changes[i + 1].first == changes[i].first) continue;
    events.push_back({{"name", "frames in flight"},
                      {"ph", "C"},
                      {"pid", 1},
                      {"ts", us(changes[i].first)},
                      {"args", {{"frames", in_flight}}}});
  }
  const auto tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp);
    if (!out) throw RuntimeError("cannot write trace file " + path.string());
    out << nlohmann::json{{"traceEvents", events}, {"displayTimeUnit", "ms"}}.dump() << "\n";
  }
  std::filesystem::rename(tmp, path);
}

namespace {
// [{lo_us, hi_us, count}, ...]: the bins of a node's call durations.
nlohmann::json histogram_json(const std::vector<Histogram::Bin>& bins) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& b : bins)
    j.push_back({{"lo_us", b.lo_ns / 1e3}, {"hi_us", b.hi_ns / 1e3}, {"count", b.count}});
  return j;
}
}  // namespace

nlohmann::json RunReport::to_json() const {
  nlohmann::json nodes_j = nlohmann::json::array();
  for (const auto& n : nodes)
    nodes_j.push_back({{"id", n.id},
                       {"type", n.type},
                       {"calls", n.calls},
                       {"timed_calls", n.timed_calls},
                       {"p50_us", n.p50_us},
                       {"p90_us", n.p90_us},
                       {"p99_us", n.p99_us},
                       {"max_us", n.max_us},
                       {"queue_wait_p50_us", n.queue_wait_p50_us},
                       {"drops", n.drops},
                       {"corrupt_inputs", n.corrupt_inputs},
                       {"corrupt_examples", n.corrupt_examples},
                       {"histogram", histogram_json(n.histogram)}});
  nlohmann::json sources_j = nlohmann::json::array();
  for (const auto& s : sources)
    sources_j.push_back(
        {{"id", s.id}, {"frames", s.frames}, {"dropped", s.dropped}, {"overflow", s.overflow}});
  return {{"graph", graph},
          {"frames", frames},
          {"frames_total", frames_total},
          {"threads", threads},
          {"seconds", seconds},
          {"fps", fps},
          {"latency_us", {{"p50", latency_p50_us}, {"p99", latency_p99_us}}},
          {"peak_rss_mb", peak_rss_mb},
          {"max_frames_in_flight", max_frames_in_flight},
          {"nodes", nodes_j},
          {"sources", sources_j},
          {"error", error}};
}

std::string RunReport::corrupt_input_warnings() const {
  std::string out;
  for (const auto& n : nodes) {
    if (!n.corrupt_inputs) continue;
    out += "node '" + n.id + "' (" + n.type + ") met " + std::to_string(n.corrupt_inputs) +
           " corrupt input" + (n.corrupt_inputs == 1 ? "" : "s") +
           " (--strict makes them errors): ";
    for (size_t i = 0; i < n.corrupt_examples.size(); ++i)
      out += (i ? "; " : "") + n.corrupt_examples[i];
    if (n.corrupt_inputs > n.corrupt_examples.size()) out += "; ...";
    out += "\n";
  }
  return out;
}

std::string RunReport::table() const {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %-22s %8s %9s %9s %9s %9s %9s %7s\n", "node", "type",
                "calls", "p50 us", "p90 us", "p99 us", "max us", "wait us", "drops");
  o << line;
  double sum_p50 = 0;
  for (const auto& n : nodes) {
    std::snprintf(line, sizeof line, "%-22s %-22s %8llu %9.1f %9.1f %9.1f %9.1f %9.1f %7llu\n",
                  n.id.c_str(), n.type.c_str(), static_cast<unsigned long long>(n.calls), n.p50_us,
                  n.p90_us, n.p99_us, n.max_us, n.queue_wait_p50_us,
                  static_cast<unsigned long long>(n.drops));
    o << line;
    sum_p50 += n.p50_us;
  }
  std::snprintf(line, sizeof line,
                "graph %s: %llu frames, %d threads, %.1f fps, latency p50 %.1f us p99 %.1f us, "
                "sum of node p50 %.1f us, peak RSS %.1f MB\n",
                graph.c_str(), static_cast<unsigned long long>(frames), threads, fps,
                latency_p50_us, latency_p99_us, sum_p50, peak_rss_mb);
  o << line;
  for (const auto& s : sources)
    if (s.dropped)
      o << "source " << s.id << ": " << s.frames << " frames admitted, " << s.dropped
        << " dropped (" << s.overflow << ")\n";
  o << corrupt_input_warnings();
  return o.str();
}

}  // namespace hf
