#include "tests/core/test_nodes.hpp"

#include <chrono>
#include <thread>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/generic/identity.hpp"

namespace hf::test {

ValidGraph graph_from_yaml(const std::string& yaml) {
  return validate(parse_graph(yaml, "test.yaml"), Registry::global());
}

uint64_t drops_of(const RunReport& r, const std::string& id) {
  for (const auto& n : r.nodes)
    if (n.id == id) return n.drops;
  return 0;
}

NodeSpec Recorder::spec() {
  return SpecBuilder<Recorder>("test_recorder", "test")
      .summary("test: records frame indices")
      .input<AnyType>("in", "any")
      .param(&Params::work_us, "work_us", "busy work per frame", 0, 1e7)
      .build();
}
void Recorder::process(ProcessContext& ctx) {
  nodes::busy_wait_us(p_.work_us);
  frames.push_back(ctx.frame());
  if (ctx.input(0).empty()) empty_frames.push_back(ctx.frame());
}

namespace {
int64_t delay_for(const DelayParams& p, int64_t frame) {
  if (p.slow_every > 0 && frame % p.slow_every == 0) return p.slow_us;
  uint64_t x = static_cast<uint64_t>(frame * 2654435761u + p.seed * 40503u);
  x ^= x >> 13;
  x *= 0x5bd1e995;
  x ^= x >> 15;
  return p.max_us ? static_cast<int64_t>(x % static_cast<uint64_t>(p.max_us + 1)) : 0;
}
void delay(const DelayParams& p, int64_t frame) {
  const int64_t us = delay_for(p, frame);
  if (p.spin)
    nodes::busy_wait_us(us);
  else
    std::this_thread::sleep_for(std::chrono::microseconds(us));
}
template <class N>
NodeSpec delay_spec(const char* name) {
  return SpecBuilder<N>(name, "test")
      .summary("test: random delay")
      .template input<AnyType>("in", "any")
      .output_like("out", "in", "same")
      .param(&DelayParams::max_us, "max_us", "max delay", 0, 1e7)
      .param(&DelayParams::seed, "seed", "seed", 0, 1e9)
      .param(&DelayParams::spin, "spin", "busy-wait instead of sleeping")
      .param(&DelayParams::slow_every, "slow_every", "every N-th frame is slow (0 = none)", 0, 1e9)
      .param(&DelayParams::slow_us, "slow_us", "delay of a slow frame", 0, 1e8)
      .build();
}
}  // namespace

NodeSpec RandomDelay::spec() {
  NodeSpec s = delay_spec<RandomDelay>("test_random_delay");
  s.concurrency = Concurrency::parallel;
  return s;
}
void RandomDelay::process(ProcessContext& ctx) {
  delay(p_, ctx.frame());
  ctx.emit("out", ctx.input(0));
}
NodeSpec SerialDelay::spec() {
  return delay_spec<SerialDelay>("test_serial_delay");
}
void SerialDelay::process(ProcessContext& ctx) {
  delay(p_, ctx.frame());
  ctx.emit("out", ctx.input(0));
}

NodeSpec FailOn::spec() {
  return SpecBuilder<FailOn>("test_fail_on", "test")
      .summary("test: throws on one frame")
      .input<AnyType>("in", "any")
      .output_like("out", "in", "same")
      .param(&Params::fail_at, "fail_at", "frame that throws", 0, 1e9)
      .parallel()
      .build();
}
void FailOn::process(ProcessContext& ctx) {
  if (ctx.frame() == p_.fail_at) throw RuntimeError("injected failure");
  ctx.emit("out", ctx.input(0));
}

NodeSpec Join2::spec() {
  return SpecBuilder<Join2>("test_join2", "test")
      .summary("test: two inputs")
      .input<AnyType>("a", "any")
      .input<AnyType>("b", "any")
      .output_like("out", "a", "a")
      .build();
}
void Join2::process(ProcessContext& ctx) {
  pairs.push_back({ctx.frame(), ctx.input("a").frame(), ctx.input("b").frame()});
  ctx.emit("out", ctx.input("a"));
}

std::atomic<int> InFlight::now{0};
std::atomic<int> InFlight::peak{0};

NodeSpec CountingSource::spec() {
  return SpecBuilder<CountingSource>("test_counting_source", "test")
      .summary("test: counts frames in flight")
      .output<int64_t>("value", "frame index")
      .param(&Params::frames, "frames", "frames", 0, 1e9)
      .build();
}
void CountingSource::process(ProcessContext& ctx) {
  if (next_ >= p_.frames) return ctx.end_of_stream();
  const int n = ++InFlight::now;
  int peak = InFlight::peak.load();
  while (n > peak && !InFlight::peak.compare_exchange_weak(peak, n)) {
  }
  ctx.emit("value", next_++);
}
NodeSpec CountingSink::spec() {
  return SpecBuilder<CountingSink>("test_counting_sink", "test")
      .summary("test: counts frames in flight")
      .input<int64_t>("in", "frame index")
      .param(&Params::work_us, "work_us", "busy work", 0, 1e7)
      .build();
}
void CountingSink::process(ProcessContext&) {
  nodes::busy_wait_us(p_.work_us);
  --InFlight::now;
}

NodeSpec Accumulate::spec() {
  return SpecBuilder<Accumulate>("test_accumulate", "test")
      .summary("test: feedback")
      .input<AnyType>("tick", "any")
      .input<int64_t>("prev", "previous sum (@prev)")
      .output<int64_t>("sum", "previous + 1")
      .build();
}
void Accumulate::process(ProcessContext& ctx) {
  const int64_t* prev = ctx.get<int64_t>("prev");
  ctx.emit("sum", (prev ? *prev : 0) + 1);
}

std::atomic<int> ConcurrencyProbe::active_parallel{0};
std::atomic<int> ConcurrencyProbe::peak_parallel{0};
std::atomic<int> ConcurrencyProbe::active_serial{0};
std::atomic<int> ConcurrencyProbe::peak_serial{0};

namespace {
void raise_peak(int n, std::atomic<int>& peak) {
  int p = peak.load();
  while (n > p && !peak.compare_exchange_weak(p, n)) {
  }
}
// A serial node must never overlap itself: 2 ms of work leaves room for a wrong overlap.
void probe(std::atomic<int>& active, std::atomic<int>& peak) {
  raise_peak(++active, peak);
  nodes::busy_wait_us(2000);
  --active;
}
// A parallel node's call waits (up to 20 s) until another call runs beside it, so two calls
// overlap however the machine is loaded if the scheduler runs them concurrently at all: the peak
// is an ordering, not a race between the OS and a fixed busy time. Once two have met, no call
// waits.
void rendezvous_probe(std::atomic<int>& active, std::atomic<int>& peak) {
  raise_peak(++active, peak);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (peak.load() < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  --active;
}
template <class N>
NodeSpec probe_spec(const char* name) {
  return SpecBuilder<N>(name, "test")
      .summary("test: concurrency probe")
      .template input<AnyType>("in", "any")
      .output_like("out", "in", "same")
      .param(&ProbeParams::parallel, "parallel", "unused marker")
      .build();
}
}  // namespace

NodeSpec ParallelProbe::spec() {
  NodeSpec s = probe_spec<ParallelProbe>("test_concurrency_probe");
  s.concurrency = Concurrency::parallel;
  return s;
}
void ParallelProbe::process(ProcessContext& ctx) {
  rendezvous_probe(ConcurrencyProbe::active_parallel, ConcurrencyProbe::peak_parallel);
  ctx.emit("out", ctx.input(0));
}
NodeSpec SerialProbe::spec() {
  return probe_spec<SerialProbe>("test_serial_concurrency_probe");
}
void SerialProbe::process(ProcessContext& ctx) {
  probe(ConcurrencyProbe::active_serial, ConcurrencyProbe::peak_serial);
  ctx.emit("out", ctx.input(0));
}

NodeSpec Stamp::spec() {
  return SpecBuilder<Stamp>("test_stamp", "test")
      .summary("test: writes pixel (0, 0) of its image, taken where possible")
      .input<cv::Mat>("image", "8UC3")
      .optional_input<AnyType>("after", "only orders this node after another")
      .output<cv::Mat>("image", "the image with pixel (0, 0) = 255")
      .takes("image")
      .parallel()
      .build();
}
void Stamp::process(ProcessContext& ctx) {
  const uint8_t* before = require_mat(ctx, "image").data;
  cv::Mat out = writable_mat(ctx, "image", CV_8UC3);
  if (out.data == before) ++taken;
  out.at<cv::Vec3b>(0, 0) = {255, 255, 255};
  ctx.emit("image", std::move(out));
}

NodeSpec PixelProbe::spec() {
  return SpecBuilder<PixelProbe>("test_pixel_probe", "test")
      .summary("test: counts images whose pixel (0, 0) is not 0")
      .input<cv::Mat>("image", "8UC3")
      .optional_input<AnyType>("also", "only orders this node after another")
      .output<int64_t>("done", "a token")
      .param(&RecorderParams::work_us, "work_us", "busy-wait before reading", 0, 1e7)
      .parallel()
      .build();
}
void PixelProbe::process(ProcessContext& ctx) {
  nodes::busy_wait_us(p_.work_us);
  const cv::Mat* m = ctx.get<cv::Mat>("image");
  if (!m) return;  // frame 0 of an @prev input
  ++seen;
  if (m->at<cv::Vec3b>(0, 0) != cv::Vec3b(0, 0, 0)) ++altered;
  ctx.emit("done", ctx.frame());
}

NodeSpec FlushCounter::spec() {
  return SpecBuilder<FlushCounter>("test_flush_counter", "test")
      .summary("test: counts packets, emits the count on the flush frame")
      .input<AnyType>("in", "any")
      .output<int64_t>("count", "packets seen, on the flush frame")
      .flush_at_end()
      .build();
}
void FlushCounter::process(ProcessContext& ctx) {
  if (ctx.flushing()) {
    flushed_at = ctx.frame();
    flush_media_time = ctx.timestamp().media_time_s;
    ctx.emit("count", seen);
    return;
  }
  seen += !ctx.input(0).empty();
}

HF_REGISTER_NODE(FlushCounter)
HF_REGISTER_NODE(Stamp)
HF_REGISTER_NODE(PixelProbe)
HF_REGISTER_NODE(ParallelProbe)
HF_REGISTER_NODE(SerialProbe)
HF_REGISTER_NODE(Recorder)
HF_REGISTER_NODE(RandomDelay)
HF_REGISTER_NODE(SerialDelay)
HF_REGISTER_NODE(FailOn)
HF_REGISTER_NODE(Join2)
HF_REGISTER_NODE(CountingSource)
HF_REGISTER_NODE(CountingSink)
HF_REGISTER_NODE(Accumulate)

}  // namespace hf::test
