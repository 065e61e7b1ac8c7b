// Per-stage cost of the Lack 2014 chain (001_..., Table 5.6) at 640x480 on one thread: 120 frames
// of synthetic_rgbd occlusion_1 are rendered once; the chain runs over them once to record every
// stage's inputs; then each stage is timed alone on its recorded inputs (frames in order, so the
// stateful stages see a real stream), and all ten stages one after the other on a frame's
// recorded inputs (BM_Chain, the same values a live chain passes on). The issue's
// target: the chain together at most 2 ms per frame (the thesis: 67 ms).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/hand/lack_types.hpp"
#include "nodes/synth/sensors.hpp"

namespace {

using Inputs = std::map<std::string, hf::Packet>;  // port -> packet

struct Stage {
  const char* id;
  const char* yaml;
  // Input port -> "node.port" it reads ("prev:" = the previous frame's value).
  std::vector<std::pair<std::string, std::string>> wires;
};

const std::vector<Stage>& stages() {
  static const std::vector<Stage> s = {
      {"locate",
       "type: lack_hand_locate",
       {{"depth", "camera.depth"}, {"palm", "prev:kalman.palm"}}},
      {"segment",
       "type: lack_depth_segment\nparams: { radius_px: 100 }",
       {{"depth", "camera.depth"}, {"seed", "locate.seed"}}},
      {"morph",
       "type: lack_morphology",
       {{"segment", "segment.segment"}, {"palm", "prev:kalman.palm"}, {"tips", "prev:tips.tips"}}},
      {"palm", "type: lack_palm_center", {{"segment", "morph.segment"}, {"depth", "camera.depth"}}},
      {"tips",
       "type: lack_fingertips",
       {{"segment", "morph.segment"}, {"palm", "palm.palm"}, {"depth", "camera.depth"}}},
      {"clusters",
       "type: lack_finger_clusters",
       {{"segment", "morph.segment"}, {"palm", "palm.palm"}, {"tips", "tips.tips"}}},
      {"joints",
       "type: lack_base_joints",
       {{"clusters", "clusters.clusters"}, {"palm", "palm.palm"}}},
      {"numbering",
       "type: lack_finger_numbering",
       {{"joints", "joints.joints"}, {"palm", "palm.palm"}}},
      {"kalman", "type: lack_kalman", {{"fingers", "numbering.fingers"}}},
      {"angles", "type: lack_joint_angles", {{"fingers", "kalman.fingers"}}},
  };
  return s;
}

const char* kOutputs[] = {"seed",     "segment", "segment", "palm",    "tips",
                          "clusters", "joints",  "fingers", "fingers", "estimate"};

// Every frame's inputs per stage, recorded from one pass of the chain.
struct Recording {
  std::vector<std::vector<Inputs>> inputs;  // [stage][frame]
};

void feed(hf::NodeRunner& r, const Inputs& in) {
  for (const auto& [port, p] : in)
    if (!p.empty()) r.set(port, p);
}

const Recording& recording() {
  static const Recording rec = [] {
    hf::synth::RgbdConfig c;
    c.sequence = "occlusion_1";
    const hf::synth::RgbdSensor sensor(c);
    const int frames = 120;
    Recording rec;
    rec.inputs.resize(stages().size());
    std::vector<std::unique_ptr<hf::NodeRunner>> runners;
    for (const Stage& s : stages()) runners.push_back(std::make_unique<hf::NodeRunner>(s.yaml));
    std::map<std::string, hf::Packet> prev;
    for (int n = 0; n < frames; ++n) {
      std::map<std::string, hf::Packet> now;
      now["camera.depth"] = hf::Packet::make(sensor.render(n).depth, {});
      for (size_t k = 0; k < stages().size(); ++k) {
        Inputs in;
        for (const auto& [port, from] : stages()[k].wires)
          in[port] = from.rfind("prev:", 0) == 0 ? prev[from.substr(5)] : now[from];
        feed(*runners[k], in);
        runners[k]->step();
        for (const auto& out : runners[k]->spec().outputs)
          now[std::string(stages()[k].id) + "." + out.name] = runners[k]->output(out.name);
        rec.inputs[k].push_back(std::move(in));
      }
      prev = now;
    }
    return rec;
  }();
  return rec;
}

void BM_Stage(benchmark::State& state, size_t k) {
  const auto& frames = recording().inputs[k];
  hf::NodeRunner r(stages()[k].yaml);
  size_t n = 0;
  for (auto _ : state) {
    feed(r, frames[n]);
    r.step();
    benchmark::DoNotOptimize(r.output(kOutputs[k]).empty());
    if (++n == frames.size()) n = 0, r.reset();
  }
}

void BM_Chain(benchmark::State& state) {
  const auto& rec = recording();
  std::vector<std::unique_ptr<hf::NodeRunner>> runners;
  for (const Stage& s : stages()) runners.push_back(std::make_unique<hf::NodeRunner>(s.yaml));
  size_t n = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < runners.size(); ++k) {
      feed(*runners[k], rec.inputs[k][n]);
      runners[k]->step();
    }
    if (++n == rec.inputs[0].size()) {
      n = 0;
      for (auto& r : runners) r->reset();
    }
  }
}

[[maybe_unused]] const bool kRegistered = [] {
  for (size_t k = 0; k < stages().size(); ++k)
    benchmark::RegisterBenchmark((std::string("BM_Stage/") + stages()[k].id).c_str(), BM_Stage, k)
        ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Chain", BM_Chain)->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
