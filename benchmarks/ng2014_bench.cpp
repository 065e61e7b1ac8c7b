// Per-node cost of the stereo AR graph (graphs/ng2014_stereo_ar.yaml, Ng, Tan, Wong) on 640x480
// synthetic_stereo pairs, input excluded. Issue 5's targets: the nodes of one stereo pair sum to at
// most 3 ms on one thread, and two threads (the left and right chains in parallel) give at least
// 1.7x the pairs per second of one.
//
// The node parameters are those of the graph file (keep them in step). Frames: 8 palm_pose frames
// (300 and 400 mm, rotated), pre-rendered, cycled. Each node runs through the NodeRunner, as in
// a graph. CPU time is reported per node; the pair benchmarks report wall time (real_time).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_invoke.h>

#include <filesystem>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/stereo/hand_features.hpp"
#include "nodes/stereo/stereo_rectify.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/synth/sensors.hpp"
#include "nodes/synth/stereo_rig.hpp"

namespace {

namespace fs = std::filesystem;
using hf::NodeRunner;

struct Frames {
  std::vector<cv::Mat> left, right;
  fs::path dir;
  Frames() {
    hf::synth::StereoConfig c;
    const hf::synth::StereoSensor s(c);
    for (int64_t n : {20, 40, 100, 130, 170, 200, 260, 330}) {
      const hf::synth::SensorFrame f = s.render(n % s.frames());
      left.push_back(f.color);
      right.push_back(f.right);
    }
    dir = fs::temp_directory_path() / "handflow-ng2014-bench";
    fs::create_directories(dir);
    hf::synth::write_stereo_rig(s.rig(), (dir / "stereo_rig.yml").string());
  }
};
const Frames& frames() {
  static const Frames f;
  return f;
}

const char* kSkin =
    "type: skin_mask\nparams: { cb_min: 108, cb_max: 127, cr_min: 133, cr_max: 173, open_px: 11, "
    "close_px: 5 }";  // as graphs/ng2014_stereo_ar.yaml

// One view's chain: rectify -> skin -> contour -> features.
struct ViewChain {
  NodeRunner rect, skin, contour, features;
  explicit ViewChain(const std::string& view)
      : rect("type: stereo_rectify\nparams: { calibration: stereo_rig.yml, view: " + view + " }"),
        skin(kSkin),
        contour("type: hand_contour\nparams: { min_perimeter: 100, min_area: 300 }"),
        features("type: hand_features\nparams: { defect_depth_px: 20, notch_fill_px: 20 }") {
    rect.set_out_dir(frames().dir);
  }
  void run(const cv::Mat& raw) {
    rect.set("image", raw);
    rect.step();
    skin.set("image", rect.output("image"));
    skin.step();
    contour.set("mask", skin.output("mask"));
    contour.step();
    features.set("contour", contour.output("contour"));
    features.step();
  }
};

struct PairChain {
  ViewChain l{"left"}, r{"right"};
  NodeRunner points{
      "type: stereo_triangulate\nparams: { calibration: stereo_rig.yml, "
      "refine_px: 6 }"};
  NodeRunner pose{"type: hand_pose\nparams: { calibration: stereo_rig.yml }"};
  NodeRunner render{"type: ar_render"};
  PairChain() {
    points.set_out_dir(frames().dir);
    pose.set_out_dir(frames().dir);
  }
  void join() {
    points.set("left", l.features.output("features"));
    points.set("right", r.features.output("features"));
    points.set("left_image", l.rect.output("image"));
    points.set("right_image", r.rect.output("image"));
    points.step();
    pose.set("points", points.output("points"));
    pose.step();
    render.set("image", l.rect.output("image"));
    render.set("pose", pose.output("pose"));
    render.set("features", l.features.output("features"));
    render.step();
  }
};

// The cost of one node: the chain runs up to it (untimed), then it alone is timed.
enum class Stage { rectify, skin, contour, features, triangulate, pose, render };

void BM_Node(benchmark::State& state, Stage stage) {
  const Frames& f = frames();
  PairChain c;
  size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const size_t k = i++ % f.left.size();
    c.l.run(f.left[k]);
    c.r.run(f.right[k]);
    c.join();
    ViewChain& v = c.l;
    switch (stage) {  // the node's inputs again (a step consumes them)
      case Stage::rectify:
        v.rect.set("image", f.left[k]);
        break;
      case Stage::skin:
        v.skin.set("image", v.rect.output("image"));
        break;
      case Stage::contour:
        v.contour.set("mask", v.skin.output("mask"));
        break;
      case Stage::features:
        v.features.set("contour", v.contour.output("contour"));
        break;
      case Stage::triangulate:
        c.points.set("left", c.l.features.output("features"));
        c.points.set("right", c.r.features.output("features"));
        c.points.set("left_image", c.l.rect.output("image"));
        c.points.set("right_image", c.r.rect.output("image"));
        break;
      case Stage::pose:
        c.pose.set("points", c.points.output("points"));
        break;
      case Stage::render:
        // A copy only the render holds, as in the graph, where it is the rectified view's last
        // reader and draws into it (writable_mat) instead of into a copy.
        c.render.set("image", c.l.rect.output("image").get<cv::Mat>().clone());
        c.render.set("pose", c.pose.output("pose"));
        c.render.set("features", c.l.features.output("features"));
        break;
    }
    state.ResumeTiming();
    switch (stage) {
      case Stage::rectify:
        v.rect.step();
        break;
      case Stage::skin:
        v.skin.step();
        break;
      case Stage::contour:
        v.contour.step();
        break;
      case Stage::features:
        v.features.step();
        break;
      case Stage::triangulate:
        c.points.step();
        break;
      case Stage::pose:
        c.pose.step();
        break;
      case Stage::render:
        c.render.step();
        break;
    }
  }
}
// A fixed count: the untimed chain before the node costs ~3 ms an iteration, and for the
// microsecond nodes (hand_pose) the library's own choice (0.5 s of timed work) meant 250,000
// iterations, a quarter of an hour.
constexpr int kNodeIterations = 1000;
BENCHMARK_CAPTURE(BM_Node, stereo_rectify, Stage::rectify)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kNodeIterations);
BENCHMARK_CAPTURE(BM_Node, skin_mask, Stage::skin)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kNodeIterations);
BENCHMARK_CAPTURE(BM_Node, hand_contour, Stage::contour)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kNodeIterations);
BENCHMARK_CAPTURE(BM_Node, hand_features, Stage::features)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kNodeIterations);
BENCHMARK_CAPTURE(BM_Node, stereo_triangulate, Stage::triangulate)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kNodeIterations);
BENCHMARK_CAPTURE(BM_Node, hand_pose, Stage::pose)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kNodeIterations);
BENCHMARK_CAPTURE(BM_Node, ar_render, Stage::render)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kNodeIterations);

// Baselines beside the two hot spots, on the same frames: the rectification as cv::remap (fixed-
// point maps, INTER_LINEAR) against stereo_rectify's BilinearRemap (the same pixels), and the palm
// centre's distance peak from the whole in-box transform (box_distance_transform + minMaxLoc +
// moments) against box_distance_peak (only the rows that can reach the plateau).
struct RectifyMaps {
  cv::Mat map1, map2;
  hf::nodes::BilinearRemap fast;
  RectifyMaps() {
    const hf::synth::StereoRig rig =
        hf::synth::read_stereo_rig((frames().dir / "stereo_rig.yml").string());
    cv::initUndistortRectifyMap(rig.M1, rig.D1, rig.R1, rig.P1, rig.size, CV_16SC2, map1, map2);
    fast.build(map1, map2);
  }
};
// Arg 1: the route (0 cv::remap, 1 BilinearRemap, 2 its track window); arg 2: 1 = cold input, the
// frames copied to 48 MB (more than this machine's 32 MB L3) as a camera's new frames are, and as
// the preloaded dataset graph reads them; 0 = the 8 frames, warm in the cache.
void BM_Rectify(benchmark::State& state) {
  const Frames& f = frames();
  static const RectifyMaps m;
  static const std::vector<cv::Mat> cold = [&f] {
    std::vector<cv::Mat> v;
    for (size_t k = 0; k < 52; ++k) v.push_back(f.left[k % f.left.size()].clone());
    return v;
  }();
  const std::vector<cv::Mat>& input = state.range(1) == 1 ? cold : f.left;
  const int route = static_cast<int>(state.range(0));
  size_t i = 0;
  for (auto _ : state) {
    cv::Mat out;
    const cv::Mat& in = input[i++ % input.size()];
    if (route == 0) {
      cv::remap(in, out, m.map1, m.map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    } else if (route == 1) {
      m.fast.apply(in, out);
    } else {  // a track window of a hand's size (348 x 432, about the palm_pose hands + 32 px)
      m.fast.apply(in, out, cv::Rect(146, 24, 348, 432) & cv::Rect({0, 0}, in.size()));
    }
    benchmark::DoNotOptimize(out.data);
  }
  state.SetLabel(std::string(route == 0   ? "cv::remap"
                             : route == 1 ? "BilinearRemap"
                                          : "BilinearRemap window") +
                 (state.range(1) == 1 ? ", cold input" : ""));
}
BENCHMARK(BM_Rectify)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

constexpr double kPlateauPx = 12;  // hand_features' plateau_px in graphs/ng2014_stereo_ar.yaml
void BM_PalmPeak(benchmark::State& state) {
  // The filled hand contours of the frames and their palm boxes, as hand_features builds them.
  struct Case {
    cv::Mat fill;
    cv::Rect box;
  };
  static const std::vector<Case> cases = [] {
    std::vector<Case> out;
    PairChain c;
    for (const cv::Mat& img : frames().left) {
      c.l.run(img);
      const auto* h = c.l.contour.get<hf::HandContour>("contour");
      const auto* ft = c.l.features.get<hf::HandFeatures2D>("features");
      if (!h || !ft) continue;
      const cv::Rect b = cv::boundingRect(h->points);
      const cv::Rect roi(b.x - 1, b.y - 1, b.width + 2, b.height + 2);
      Case k{cv::Mat::zeros(roi.size(), CV_8UC1), (ft->palm_box & roi) - roi.tl()};
      cv::drawContours(k.fill, std::vector<std::vector<cv::Point>>{h->points}, 0, 255, cv::FILLED,
                       cv::LINE_8, cv::noArray(), 0, -roi.tl());
      out.push_back(std::move(k));
    }
    return out;
  }();
  const bool pruned = state.range(0) == 1;
  size_t i = 0;
  for (auto _ : state) {
    const Case& k = cases[i++ % cases.size()];
    if (pruned) {
      benchmark::DoNotOptimize(hf::nodes::box_distance_peak(k.fill, k.box, kPlateauPx));
    } else {
      const cv::Mat dist = hf::nodes::box_distance_transform(k.fill, k.box);
      double max_v = 0;
      cv::minMaxLoc(dist, nullptr, &max_v);
      benchmark::DoNotOptimize(cv::moments(dist >= static_cast<float>(max_v - kPlateauPx), true));
    }
  }
  state.SetLabel(pruned ? "box_distance_peak" : "whole box transform");
}
BENCHMARK(BM_PalmPeak)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A whole stereo pair; threads = 1: the views one after the other; threads = 2: the two view
// chains in parallel (tbb), as the graph's parallel nodes run them.
void BM_Pair(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const Frames& f = frames();
  PairChain c;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % f.left.size();
    if (threads > 1) {
      tbb::parallel_invoke([&] { c.l.run(f.left[k]); }, [&] { c.r.run(f.right[k]); });
    } else {
      c.l.run(f.left[k]);
      c.r.run(f.right[k]);
    }
    c.join();
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Pair)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
