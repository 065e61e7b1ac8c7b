// Engine overhead and pipelining, each beside its baseline in the same binary:
//  - a chain of 10 identity nodes per frame: handflow vs the same topology written directly in
//    tbb::flow (input_node + limiter + function_nodes) vs a sequential loop;
//  - 4 serial nodes of 1 ms busy work: frames per second on 1 and 2 threads;
//  - 4 nodes of 1 ms busy work or sleep (serial and parallel) with the graph's default settings
//    (no max_in_flight given): the 2-thread / 1-thread throughput ratio, both measured in each
//    iteration (issue 25's target: >= 1.9x). Run with repetitions for the median:
//      engine_bench --benchmark_filter=Speedup --benchmark_repetitions=7 \
//        --benchmark_report_aggregates_only=true
// Counters: `ns_per_node_frame` (time per frame per node), `fps`, `speedup`.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/task_arena.h>

#include <chrono>
#include <opencv2/core.hpp>
#include <thread>

#include "core/graph_config.hpp"
#include "core/mat.hpp"
#include "core/packet.hpp"
#include "core/registry.hpp"
#include "core/scheduler.hpp"
#include "nodes/generic/identity.hpp"

namespace {

// 1 ms of sleep per frame: the pipelining figure of a graph whose nodes wait (a camera, a
// device, I/O) does not depend on how busy the machine's cores are, so it isolates the engine
// (credits, hand-offs, idle workers) from the other work on a shared VM. Serial and parallel.
struct SleepParams {
  int64_t sleep_us = 1000;
};
template <class Self, bool kParallel>
class SleepNode : public hf::Node {
 public:
  using Params = SleepParams;
  explicit SleepNode(const Params& p) : p_(p) {}
  static hf::NodeSpec spec(const char* name) {
    hf::SpecBuilder<Self> b(name, "bench");
    b.summary("sleeps, then passes its input on")
        .template input<hf::AnyType>("in", "any packet")
        .output_like("out", "in", "the same packet")
        .param(&Params::sleep_us, "sleep_us", "sleep this long per frame", 0, 1e6);
    if (kParallel) b.parallel();
    return b.build();
  }
  void process(hf::ProcessContext& ctx) override {
    std::this_thread::sleep_for(std::chrono::microseconds(p_.sleep_us));
    ctx.emit("out", ctx.input("in"));
  }

 private:
  Params p_;
};
struct BenchSleep final : SleepNode<BenchSleep, true> {
  using SleepNode::SleepNode;
  static hf::NodeSpec spec() { return SleepNode::spec("bench_sleep"); }
};
struct BenchSerialSleep final : SleepNode<BenchSerialSleep, false> {
  using SleepNode::SleepNode;
  static hf::NodeSpec spec() { return SleepNode::spec("bench_serial_sleep"); }
};
HF_REGISTER_NODE(BenchSleep)
HF_REGISTER_NODE(BenchSerialSleep)

constexpr int kChain = 10;
constexpr int kFrames = 20000;
constexpr int kInFlight = 4;

// A 1x1 frame per iteration, as test_source emits, so every variant allocates the same payload.
cv::Mat tiny_frame(int64_t i) {
  return cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(static_cast<double>(i % 255)));
}

// `in_flight` 0: the graph's default (no scheduler section).
std::string chain_yaml(const char* type, int work_us, int64_t frames, int width,
                       int in_flight = kInFlight) {
  std::string y =
      "graph: chain\n" +
      (in_flight ? "scheduler: { max_in_flight: " + std::to_string(in_flight) + " }\n"
                 : std::string()) +
      "nodes:\n  - { id: src, type: test_source, params: { frames: " + std::to_string(frames) +
      ", width: " + std::to_string(width) + ", height: " + std::to_string(width) +
      ", pattern: black } }\n";
  std::string prev = "src.image";
  for (int i = 0; i < (work_us ? 4 : kChain); ++i) {
    const std::string id = "n" + std::to_string(i);
    const bool sleeps = std::string(type).find("sleep") != std::string::npos;
    y += "  - { id: " + id + ", type: " + type + ", inputs: { in: " + prev + " }, params: { " +
         (sleeps ? "sleep_us: " : "work_us: ") + std::to_string(work_us) + " } }\n";
    prev = id + ".out";
  }
  y += "  - { id: sink, type: null_sink, inputs: { in: " + prev + " } }\n";
  return y;
}

// ns per frame per node, from the wall time of all iterations.
void set_counters(benchmark::State& state, int64_t frames, int nodes) {
  state.counters["ns_per_node_frame"] =
      benchmark::Counter(static_cast<double>(frames * nodes) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// handflow: test_source -> 10 x identity -> null_sink.
void BM_Handflow_IdentityChain(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const char* type = state.range(1) ? "identity" : "serial_identity";
  const hf::ValidGraph g = hf::validate(hf::parse_graph(chain_yaml(type, 0, kFrames, 1), "chain"),
                                        hf::Registry::global());
  hf::RunOptions o;
  o.threads = threads;
  hf::Scheduler s(g, o);
  for (auto _ : state) {
    const hf::RunReport r = s.run();
    if (!r.error.empty()) state.SkipWithError(r.error.c_str());
  }
  set_counters(state, kFrames, kChain);
  state.SetItemsProcessed(state.iterations() * kFrames);
}

// The same topology written directly in tbb::flow, carrying the same packets.
void BM_RawTbbFlow_IdentityChain(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const auto conc = state.range(1) ? tbb::flow::unlimited : tbb::flow::serial;
  tbb::task_arena arena(threads);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::flow::graph g;
      int64_t next = 0;
      tbb::flow::input_node<hf::Packet> src(g, [&](tbb::flow_control& fc) {
        if (next >= kFrames) {
          fc.stop();
          return hf::Packet();
        }
        const int64_t i = next++;
        return hf::Packet::make(tiny_frame(i), hf::Timestamp{i, 0, 0});
      });
      tbb::flow::limiter_node<hf::Packet> limit(g, kInFlight);
      std::vector<std::unique_ptr<tbb::flow::function_node<hf::Packet, hf::Packet>>> chain;
      for (int i = 0; i < kChain; ++i)
        chain.push_back(std::make_unique<tbb::flow::function_node<hf::Packet, hf::Packet>>(
            g, conc, [](hf::Packet p) { return p; }));
      int64_t received = 0;
      tbb::flow::function_node<hf::Packet, tbb::flow::continue_msg> sink(
          g, tbb::flow::serial, [&](const hf::Packet& p) {
            benchmark::DoNotOptimize(p.frame());
            ++received;
            return tbb::flow::continue_msg();
          });
      tbb::flow::make_edge(src, limit);
      tbb::flow::make_edge(limit, *chain[0]);
      for (int i = 1; i < kChain; ++i) tbb::flow::make_edge(*chain[i - 1], *chain[i]);
      tbb::flow::make_edge(*chain.back(), sink);
      tbb::flow::make_edge(sink, limit.decrementer());
      src.activate();
      g.wait_for_all();
      benchmark::DoNotOptimize(received);
    });
  }
  set_counters(state, kFrames, kChain);
  state.SetItemsProcessed(state.iterations() * kFrames);
}

// A sequential loop: the same packets through 10 pass-through calls.
void BM_Sequential_IdentityChain(benchmark::State& state) {
  for (auto _ : state) {
    for (int64_t i = 0; i < kFrames; ++i) {
      hf::Packet p = hf::Packet::make(tiny_frame(i), hf::Timestamp{i, 0, 0});
      for (int k = 0; k < kChain; ++k) {
        hf::Packet q = p;
        benchmark::DoNotOptimize(q);
        p = std::move(q);
      }
      benchmark::DoNotOptimize(p.frame());
    }
  }
  set_counters(state, kFrames, kChain);
  state.SetItemsProcessed(state.iterations() * kFrames);
}

// Pipelining: 4 serial nodes of 1 ms busy work each; fps on 1 and 2 threads.
void BM_Handflow_Pipeline4x1ms(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  constexpr int64_t kPipeFrames = 200;
  const hf::ValidGraph g =
      hf::validate(hf::parse_graph(chain_yaml("serial_identity", 1000, kPipeFrames, 1), "pipe"),
                   hf::Registry::global());
  hf::RunOptions o;
  o.threads = threads;
  hf::Scheduler s(g, o);
  for (auto _ : state) s.run();
  state.counters["fps"] = benchmark::Counter(static_cast<double>(kPipeFrames) * state.iterations(),
                                             benchmark::Counter::kIsRate);
}

// Pipelining at the default settings: per iteration the same graph (4 nodes of 1 ms busy work,
// serial or parallel, the default max_in_flight) runs on 1 and on 2 threads; `speedup` is the
// ratio of the two throughputs, `fps_1`/`fps_2` the throughputs themselves.
// Arguments: parallel (0: serial nodes, 1: parallel ones), sleep (0: busy work, 1: sleeping),
// in_flight (the source's max_in_flight; 0: the default).
void BM_Handflow_Pipeline4x1ms_Speedup(benchmark::State& state) {
  static const char* const kTypes[2][2] = {{"serial_identity", "bench_serial_sleep"},
                                           {"identity", "bench_sleep"}};
  const char* type = kTypes[state.range(0) ? 1 : 0][state.range(1) ? 1 : 0];
  constexpr int64_t kPipeFrames = 100;
  const hf::ValidGraph g = hf::validate(
      hf::parse_graph(chain_yaml(type, 1000, kPipeFrames, 1, static_cast<int>(state.range(2))),
                      "pipe"),
      hf::Registry::global());
  double speedup = 0, fps[2] = {0, 0};
  for (auto _ : state) {
    double seconds[2];
    for (int threads = 1; threads <= 2; ++threads) {
      hf::RunOptions o;
      o.threads = threads;
      hf::Scheduler s(g, o);
      const hf::RunReport r = s.run();
      if (!r.error.empty()) state.SkipWithError(r.error.c_str());
      seconds[threads - 1] = r.seconds;
      fps[threads - 1] += r.frames_total / r.seconds;
    }
    speedup += seconds[0] / seconds[1];
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["speedup"] = speedup / n;
  state.counters["fps_1"] = fps[0] / n;
  state.counters["fps_2"] = fps[1] / n;
}

}  // namespace

BENCHMARK(BM_Sequential_IdentityChain)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RawTbbFlow_IdentityChain)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "parallel"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Handflow_IdentityChain)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "parallel"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Handflow_Pipeline4x1ms)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_Handflow_Pipeline4x1ms_Speedup)
    ->ArgsProduct({{0, 1}, {0, 1}, {0}})
    ->ArgsProduct({{1}, {1}, {2, 3, 4, 6, 8}})
    ->ArgNames({"parallel", "sleep", "in_flight"})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
