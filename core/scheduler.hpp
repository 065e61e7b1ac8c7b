// The scheduler: compiles a validated graph into a tbb::flow::graph and streams frames through it.
// See core/README.md for packet flow, threading and backpressure.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "core/graph_config.hpp"
#include "core/profiler.hpp"

namespace hf {

struct RunOptions {
  int threads = -1;         // -1: the graph's `scheduler.threads`; 0: all cores
  int64_t max_frames = -1;  // stop after this many frames (-1: until the sources end)
  int64_t warmup = 0;       // frames run but left out of the statistics
  std::filesystem::path out_dir = ".";
  bool trace = false;  // record a Chrome trace (write it with write_trace)
  // --strict: a corrupt input (ProcessContext::corrupt_input) is an error of its node, not a
  // counted warning.
  bool strict = false;
};

struct Progress {
  int64_t frames_done = 0;
  int64_t frames_expected = -1;  // -1 when unknown
  double seconds = 0;
};

// A source's credits when neither it nor the graph sets max_in_flight: 4 per thread (at least
// 4) for a file source, so each thread has a frame running, one finished but waiting for an
// earlier one at a serial node, and one queued (4 in all on 2 threads left the second thread
// idle a fifth of the time: core/README.md, "Backpressure"); 4 for a live source, whose frames
// should wait in its drop_oldest ring rather than in the graph.
int default_max_in_flight(int threads, bool live);

class Scheduler {
 public:
  Scheduler(const ValidGraph& graph, RunOptions options);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Opens every node (first call) or resets every node (later calls), streams until the sources
  // end, a stop is requested or a node fails, and returns the report. A node error is reported in
  // RunReport::error ("node 'x' (type) failed on frame 17: ..."), not thrown. Open failures throw
  // RuntimeError naming the node.
  RunReport run();
  // Closes every node (flushes sinks). Called by the destructor when not called before; returns
  // the close errors, if any.
  std::string close();

  // Drains the frames in flight and ends the stream. Safe to call from a signal handler.
  void request_stop();
  Progress progress() const;
  void write_trace(const std::filesystem::path& path) const;

  // Access to a node instance (tests).
  Node* node(const std::string& id);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hf
