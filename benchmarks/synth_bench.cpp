// Rendering cost of the synthetic sensors. Issue 3's target: one 640x480 RGB-D frame (colour,
// depth, mask, ground truth) in at most 10 ms on one core.
#include <benchmark/benchmark.h>

#include "nodes/synth/sensors.hpp"

namespace {

using namespace hf::synth;

void BM_RgbdFrame(benchmark::State& state, const char* sequence) {
  RgbdConfig c;
  c.sequence = sequence;
  const RgbdSensor s(c);
  int64_t n = 0;
  for (auto _ : state) {
    SensorFrame f = s.render(n);
    benchmark::DoNotOptimize(f.depth.data);
    n = (n + 1) % s.frames();
  }
}
BENCHMARK_CAPTURE(BM_RgbdFrame, occlusion_1, "occlusion_1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RgbdFrame, palm_pose, "palm_pose")->Unit(benchmark::kMillisecond);

void BM_StereoFrame(benchmark::State& state) {
  StereoConfig c;
  const StereoSensor s(c);
  int64_t n = 0;
  for (auto _ : state) {
    SensorFrame f = s.render(n);
    benchmark::DoNotOptimize(f.right.data);
    n = (n + 1) % s.frames();
  }
}
BENCHMARK(BM_StereoFrame)->Unit(benchmark::kMillisecond);

void BM_EgocentricFrame(benchmark::State& state) {
  EgocentricConfig c;
  c.sequence = "gestures";
  const EgocentricSensor s(c);
  int64_t n = 0;
  for (auto _ : state) {
    SensorFrame f = s.render(n);
    benchmark::DoNotOptimize(f.color.data);
    n = (n + 1) % s.frames();
  }
}
BENCHMARK(BM_EgocentricFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
