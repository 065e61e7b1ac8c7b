// Nodes that exist only in the engine tests: recorders, random delays, failure injection.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/graph_config.hpp"
#include "core/node.hpp"
#include "core/scheduler.hpp"

namespace hf::test {

// Validates a graph given as YAML text (file name "test.yaml" in messages).
ValidGraph graph_from_yaml(const std::string& yaml);

// The node instance `id` of a scheduler, as its class; throws when it is not one.
template <class N>
N& node_as(Scheduler& s, const std::string& id) {
  auto* n = dynamic_cast<N*>(s.node(id));
  if (!n) throw std::runtime_error("no node " + id);
  return *n;
}

// The frames node `id` dropped in a run (0 when it is not in the report).
uint64_t drops_of(const RunReport& r, const std::string& id);

// Runs `fn` with a deadline, so a deadlock fails the test instead of hanging it.
template <class F>
auto with_timeout(F fn, int seconds = 60) {
  auto fut = std::async(std::launch::async, fn);
  if (fut.wait_for(std::chrono::seconds(seconds)) != std::future_status::ready) {
    ADD_FAILURE() << "timed out after " << seconds << " s";
    std::abort();  // a hung scheduler cannot be unwound
  }
  return fut.get();
}

// Sink recording the frame index (and emptiness) of every packet it sees, in arrival order.
struct RecorderParams {
  int64_t work_us = 0;
};
class Recorder final : public Node {
 public:
  using Params = RecorderParams;
  static NodeSpec spec();
  explicit Recorder(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  std::vector<int64_t> frames, empty_frames;

 private:
  Params p_;
};

// Serial node asking for the flush frame: counts the non-empty packets it sees and emits the count
// on the flush frame only.
struct FlushCounterParams {};
class FlushCounter final : public Node {
 public:
  using Params = FlushCounterParams;
  static NodeSpec spec();
  explicit FlushCounter(const Params&) {}
  void process(ProcessContext& ctx) override;
  int64_t seen = 0, flushed_at = -1;
  double flush_media_time = -1;
};

// Parallel pass-through sleeping a pseudo-random 0..max_us per frame (deterministic per seed).
struct DelayParams {
  int64_t max_us = 500;
  int64_t seed = 1;
  bool spin = false;
  int64_t slow_every = 0;  // > 0: every slow_every-th frame takes slow_us instead
  int64_t slow_us = 0;
};
class RandomDelay final : public Node {
 public:
  using Params = DelayParams;
  static NodeSpec spec();
  explicit RandomDelay(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};
// The same, serial.
class SerialDelay final : public Node {
 public:
  using Params = DelayParams;
  static NodeSpec spec();
  explicit SerialDelay(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// Throws on frame `fail_at` (pass-through otherwise).
struct FailParams {
  int64_t fail_at = 17;
};
class FailOn final : public Node {
 public:
  using Params = FailParams;
  static NodeSpec spec();
  explicit FailOn(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// Two inputs; records (frame, frame of a, frame of b) and emits a's packet.
class Join2 final : public Node {
 public:
  using Params = NoParams;
  static NodeSpec spec();
  void process(ProcessContext& ctx) override;
  std::vector<std::array<int64_t, 3>> pairs;
};

// Parallel: writes 255 into pixel (0, 0) of its input image by writable_mat (so the input is
// taken where the graph allows it) and emits it; `taken` counts the frames whose image was the
// input's own (no copy). `after` (any, optional) only orders it after another node.
class Stamp final : public Node {
 public:
  using Params = NoParams;
  static NodeSpec spec();
  void process(ProcessContext& ctx) override;
  std::atomic<int> taken{0};
};
// Parallel: reads its image after spinning work_us, counts the frames whose pixel (0, 0) is not
// 0 (a Stamp's write seen by another reader) and emits a token. `also` (any, optional) only
// orders it after another node.
class PixelProbe final : public Node {
 public:
  using Params = RecorderParams;
  static NodeSpec spec();
  explicit PixelProbe(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  std::atomic<int> seen{0}, altered{0};

 private:
  Params p_;
};

// Counts frames between an instrumented source and sink, across all graphs in the process.
struct InFlight {
  static std::atomic<int> now, peak;
  static void reset() { now = 0, peak = 0; }
};
struct CountingSourceParams {
  int64_t frames = 100;
};
class CountingSource final : public Node {
 public:
  using Params = CountingSourceParams;
  static NodeSpec spec();
  explicit CountingSource(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  int64_t next_ = 0;
};
class CountingSink final : public Node {
 public:
  using Params = RecorderParams;
  static NodeSpec spec();
  explicit CountingSink(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// Accumulates: out = previous frame's `acc` + 1 (reads its own output @prev).
class Accumulate final : public Node {
 public:
  using Params = NoParams;
  static NodeSpec spec();
  void process(ProcessContext& ctx) override;
};

// Pass-through that busy-waits 2 ms and records how many calls overlap.
struct ProbeParams {
  bool parallel = false;
};
struct ConcurrencyProbe {
  static std::atomic<int> active_parallel, peak_parallel, active_serial, peak_serial;
  static void reset() { active_parallel = peak_parallel = active_serial = peak_serial = 0; }
};
class ParallelProbe final : public Node {
 public:
  using Params = ProbeParams;
  static NodeSpec spec();
  explicit ParallelProbe(const Params&) {}
  void process(ProcessContext& ctx) override;
};
class SerialProbe final : public Node {
 public:
  using Params = ProbeParams;
  static NodeSpec spec();
  explicit SerialProbe(const Params&) {}
  void process(ProcessContext& ctx) override;
};

}  // namespace hf::test
