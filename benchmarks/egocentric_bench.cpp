// Per-frame cost of the egocentric system's chains (graphs/egocentric_swipe.yaml) on 800x600
// synthetic frames, one thread. Issue 6's targets: the screen-region chain at most 5 ms and the
// fingertip + swipe chain at most 2 ms (medians). Each node runs through a NodeRunner, as in the
// graph; the frames are rendered before timing. Also the denoisers (the paper's NLM and the fast
// alternatives) and the real ESP32 screen frames through the screen chain.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "core/data.hpp"
#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/synth/sensors.hpp"

namespace {

std::vector<cv::Mat> synthetic_frames(int n) {
  hf::synth::EgocentricConfig c;
  c.sequence = "gestures";
  const hf::synth::EgocentricSensor s(c);
  std::vector<cv::Mat> out;
  for (int i = 0; i < n; ++i) out.push_back(s.render(i * 3 % s.frames()).color);
  return out;
}

struct Node {
  std::unique_ptr<hf::NodeRunner> r;
  explicit Node(const std::string& yaml) : r(std::make_unique<hf::NodeRunner>(yaml)) {}
};

// The screen chain of the graph; returns the region packet.
struct ScreenChain {
  Node edges{"type: canny_edges"}, hough{"type: hough_lines"}, filter{"type: line_filter"},
      extend{"type: line_extend"}, cross{"type: line_intersections"},
      corners{"type: screen_corners\nparams: { select: contrast }"}, refine{"type: harris_refine"},
      pose{"type: screen_pose"}, roi{"type: screen_region"};
  explicit ScreenChain(const std::string& select = "contrast", bool search_near_region = true)
      : corners("type: screen_corners\nparams: { select: " + select + ", max_lines: 100 }"),
        search_near_region_(search_near_region) {}
  bool search_near_region_;
  hf::Packet run(const cv::Mat& frame) {
    auto step = [](Node& n) { n.r->step(); };
    edges.r->set("image", frame);
    step(edges);
    hough.r->set("edges", edges.r->output("edges"));
    if (search_near_region_) hough.r->set("region", roi.r->output("region"));  // @prev
    step(hough);
    filter.r->set("lines", hough.r->output("lines"));
    step(filter);
    extend.r->set("lines", filter.r->output("lines"));
    step(extend);
    cross.r->set("lines", extend.r->output("lines"));
    step(cross);
    corners.r->set("points", cross.r->output("points"));
    corners.r->set("image", frame);
    corners.r->set("edges", edges.r->output("edges"));
    step(corners);
    refine.r->set("image", frame);
    refine.r->set("quad", corners.r->output("quad"));
    step(refine);
    pose.r->set("quad", refine.r->output("quad"));
    step(pose);
    roi.r->set("quad", refine.r->output("quad"));
    step(roi);
    return roi.r->output("region");
  }
};

void BM_ScreenChain(benchmark::State& state) {
  const auto frames = synthetic_frames(60);
  ScreenChain chain;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(chain.run(frames[i]));
    i = (i + 1) % frames.size();
  }
}
BENCHMARK(BM_ScreenChain)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly();

// The same without the feedback search box: Hough over the whole frame every time.
void BM_ScreenChainFullFrame(benchmark::State& state) {
  const auto frames = synthetic_frames(60);
  ScreenChain chain("contrast", false);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(chain.run(frames[i]));
    i = (i + 1) % frames.size();
  }
}
BENCHMARK(BM_ScreenChainFullFrame)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

void BM_FingertipAndSwipe(benchmark::State& state) {
  const auto frames = synthetic_frames(60);
  ScreenChain screen;
  std::vector<hf::Packet> regions;
  for (const auto& f : frames) regions.push_back(screen.run(f));
  Node skin{"type: skin_mask"}, inroi{"type: region_mask"},
      hand{"type: hand_contour\nparams: { min_perimeter: 60, min_area: 150 }"},
      tip{"type: pointing_fingertip"}, smooth{"type: one_euro_filter"},
      swipe{"type: swipe_detector"};
  size_t i = 0;
  for (auto _ : state) {
    skin.r->set("image", frames[i]);
    skin.r->step();
    inroi.r->set("mask", skin.r->output("mask"));
    inroi.r->set("region", regions[i]);
    inroi.r->step();
    hand.r->set("mask", inroi.r->output("mask"));
    hand.r->step();
    tip.r->set("contour", hand.r->output("contour"));
    tip.r->set("region", regions[i]);
    tip.r->step();
    smooth.r->set("tip", tip.r->output("tip"));
    smooth.r->step();
    swipe.r->set("tip", smooth.r->output("tip"));
    swipe.r->set("region", regions[i]);
    swipe.r->step();
    benchmark::DoNotOptimize(swipe.r->output("event"));
    i = (i + 1) % frames.size();
  }
}
BENCHMARK(BM_FingertipAndSwipe)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

void BM_RealScreenFrames(benchmark::State& state) {
  std::vector<cv::String> files;
  cv::glob((hf::data_dir() / "esp32-cam/screen-frames/*.jpg").string(), files);
  std::vector<cv::Mat> frames;
  for (const auto& f : files) frames.push_back(cv::imread(f));
  if (frames.empty()) return state.SkipWithError("no esp32-cam/screen-frames data");
  ScreenChain chain("support", false);  // unrelated stills: no previous region
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(chain.run(frames[i]));
    i = (i + 1) % frames.size();
  }
}
BENCHMARK(BM_RealScreenFrames)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

void BM_Denoise(benchmark::State& state, const char* method) {
  const auto frames = synthetic_frames(4);
  hf::NodeRunner r(std::string("type: denoise\nparams: { method: ") + method + " }");
  size_t i = 0;
  for (auto _ : state) {
    r.set("image", frames[i]);
    r.step();
    benchmark::DoNotOptimize(r.output("image"));
    i = (i + 1) % frames.size();
  }
}
BENCHMARK_CAPTURE(BM_Denoise, nlm, "nlm")->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_Denoise, bilateral, "bilateral")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Denoise, median, "median")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
