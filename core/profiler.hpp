// Profiler: lock-free latency histograms per node and per graph, optional Chrome trace, and the
// run report that `handflow bench` prints and writes as JSON.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hf {

// Log-linear histogram of nanosecond durations: 64 sub-buckets per power of two, so a reported
// percentile is within 1.6% of the true one. Constant memory, lock-free add.
class Histogram {
 public:
  static constexpr int kSub = 64;
  static constexpr int kBuckets = kSub + 36 * kSub;  // up to 2^42 ns (~73 min)

  // One relaxed increment (plus a rare CAS for a new maximum): cheap on the hot path.
  void add(int64_t ns);
  // The same for a histogram only one thread writes at a time (a serial node's): no locked
  // instruction at all.
  void add_exclusive(int64_t ns);
  uint64_t count() const;
  int64_t max() const { return max_.load(std::memory_order_relaxed); }
  // q in [0, 1]; 0 when empty.
  int64_t percentile(double q) const;
  // The non-empty bins at 8 per power of two (each 1/8 of an octave wide, below 64 ns one bin),
  // in increasing order: [lo_ns, hi_ns) and the count. For plots and the bench JSON.
  struct Bin {
    int64_t lo_ns, hi_ns;
    uint64_t count;
  };
  std::vector<Bin> bins() const;

 private:
  static int bucket(int64_t ns);
  static int64_t bucket_value(int b);

  std::array<std::atomic<uint64_t>, kBuckets> counts_{};
  std::atomic<int64_t> max_{0};
};

int64_t now_ns();         // steady clock
double peak_rss_mb();     // VmHWM of this process
double current_rss_mb();  // VmRSS of this process

struct TraceEvent {
  int node;
  int64_t frame;
  int64_t start_ns, end_ns;
};

// Records one slice per node call per thread when enabled; writes the Chrome trace format
// (chrome://tracing, ui.perfetto.dev): the process named after the graph, one track per worker or
// capture thread, each slice named after its node with the node's type and the frame in its
// args, flow arrows linking one frame's slices from its source to its last node, and a "frames in
// flight" counter (a frame is in flight from its first slice's start to its last slice's end).
class Tracer {
 public:
  explicit Tracer(bool enabled) : enabled_(enabled) {}
  bool enabled() const { return enabled_; }
  // `track`: the worker slot (0..threads-1) or another stable id for non-worker threads.
  void record(int track, const TraceEvent& e);
  struct NodeName {
    std::string id, type;
  };
  void write(const std::filesystem::path& path, const std::string& graph,
             const std::vector<NodeName>& nodes, int64_t origin_ns) const;

 private:
  bool enabled_;
  mutable std::mutex mu_;
  std::vector<std::pair<int, TraceEvent>> events_;
};

struct NodeReport {
  std::string id, type;
  uint64_t calls = 0, drops = 0;
  uint64_t timed_calls = 0;  // calls behind the percentiles (sub-2-us nodes are sampled 1 in 8)
  double p50_us = 0, p90_us = 0, p99_us = 0, max_us = 0, queue_wait_p50_us = 0;
  // Corrupt inputs the node met and went on without (ProcessContext::corrupt_input).
  uint64_t corrupt_inputs = 0;
  std::vector<std::string> corrupt_examples;  // the first few, each naming the file or frame
  std::vector<Histogram::Bin> histogram;      // the timed calls' durations (Histogram::bins)
};

struct SourceReport {
  std::string id;
  uint64_t frames = 0, dropped = 0;
  std::string overflow;
};

struct RunReport {
  std::string graph;
  uint64_t frames = 0;  // completed frames that were measured (after warm-up)
  uint64_t frames_total = 0;
  int threads = 0;
  double seconds = 0, fps = 0;
  double latency_p50_us = 0, latency_p99_us = 0;
  double peak_rss_mb = 0;
  int max_frames_in_flight = 0;
  std::vector<NodeReport> nodes;
  std::vector<SourceReport> sources;
  std::string error;         // empty when the run succeeded
  std::string error_node;    // the failed node's id, with `error` from a node's process()
  int64_t error_frame = -1;  // the frame it failed on
  bool interrupted = false;  // stopped by request (Ctrl-C, SIGTERM, SIGHUP)
  int stop_signal = 0;       // the signal that stopped the run (run_graph), 0 = none

  nlohmann::json to_json() const;
  // One line per node that met corrupt inputs: how many and the first few by name ("" none).
  std::string corrupt_input_warnings() const;
  std::string table() const;  // the per-node table `handflow bench` prints
};

}  // namespace hf
