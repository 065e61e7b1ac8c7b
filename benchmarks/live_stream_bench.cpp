// Capture-to-swipe-event latency of graphs/egocentric_swipe.live.yaml on a live MJPEG stream
// (issue 22): each of EgoGestAR's 16 swipe videos is served at 30 fps over HTTP as the ESP32
// camera serves it (tests/common/mjpeg_server.hpp), the graph runs on it as a live source, and
// a sink records when each swipe event arrives. Per event:
//   latency = arrival - (the event frame's capture - (its media time - stroke_end_s)),
// i.e. from the capture of the frame on which the fingertip came to rest to the event leaving the
// graph: the swipe detector's wait after the stroke (settle_s, shape_hold_s) plus the frame's
// time in the graph. (The stream has no clock of its own, so a frame's media time is its capture
// time since the first frame, on the same clock.) The camera's own exposure and the network are
// not in it. Also per-frame latency (capture -> last sink) and dropped frames.
//
// Usage: build/benchmarks/live_stream_bench [--threads N] [--fps F] [--only NAME-PART]
//   (HANDFLOW_DATA: the data folder)
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "core/data.hpp"
#include "core/graph_config.hpp"
#include "core/profiler.hpp"
#include "core/registry.hpp"
#include "core/scheduler.hpp"
#include "nodes/gesture/gesture_types.hpp"
#include "tests/common/mjpeg_server.hpp"

namespace {

struct Arrival {
  int64_t arrival_ns, capture_ns;
  double media_s;
  hf::SwipeEvent event;
};
std::mutex g_mu;
std::vector<Arrival> g_arrivals;

// The sink: when each swipe event leaves the graph.
class EventClock final : public hf::Node {
 public:
  struct Params {};
  static hf::NodeSpec spec() {
    return hf::SpecBuilder<EventClock>("bench_event_clock", "bench")
        .summary("Records when each swipe event arrives (live_stream_bench).")
        .input<hf::SwipeEvent>("event", "swipe events")
        .build();
  }
  explicit EventClock(const Params&) {}
  void process(hf::ProcessContext& ctx) override {
    const auto* e = ctx.get<hf::SwipeEvent>("event");
    if (!e) return;
    const int64_t now = hf::now_ns();
    std::lock_guard lock(g_mu);
    g_arrivals.push_back({now, ctx.timestamp().capture_ns, ctx.timestamp().media_time_s, *e});
  }
};
HF_REGISTER_NODE(EventClock)

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 0;
  double fps = 30;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads"))
      threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--fps"))
      fps = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--only"))
      only = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: live_stream_bench [--threads N] [--fps F] [--only NAME]\n");
      return 2;
    }
  }
  const auto dir = hf::data_dir() / "hands" / "egogestar";
  if (!std::filesystem::is_directory(dir)) {
    std::fprintf(stderr, "live_stream_bench: no EgoGestAR videos in %s (set HANDFLOW_DATA)\n",
                 dir.c_str());
    return 1;
  }
  std::vector<std::string> videos;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    const std::string name = f.path().filename().string();
    for (const char* d : {"left", "right", "up", "down"})
      if (name.rfind(std::string("testvideo_") + d + "_", 0) == 0 &&
          name.find(only) != std::string::npos)
        videos.push_back(f.path());
  }
  std::sort(videos.begin(), videos.end());
  std::printf("live_stream_bench: %zu swipe videos served at %.0f fps, threads %d\n", videos.size(),
              fps, threads);

  std::vector<double> event_ms, wait_ms, frame_p50_ms, frame_p99_ms;
  uint64_t admitted = 0, dropped = 0;
  int right = 0;
  for (const auto& v : videos) {
    hf::test::MjpegServer server(hf::test::MjpegServer::jpegs_of(v), fps);
    hf::GraphConfig g = hf::load_graph_file(std::string(HANDFLOW_SOURCE_DIR) +
                                            "/graphs/egocentric_swipe.live.yaml");
    hf::apply_set(g, "camera.uri=" + server.url());
    g.nodes.push_back(
        hf::added_node("clock", "bench_event_clock", "event", "swipe.event", "live_stream_bench"));
    hf::RunOptions ro;
    ro.threads = threads;
    ro.out_dir = std::filesystem::temp_directory_path();
    const size_t before = g_arrivals.size();
    hf::Scheduler s(hf::validate(g, hf::Registry::global()), ro);
    const hf::RunReport r = s.run();
    s.close();
    server.wait();
    if (!r.error.empty()) {
      std::fprintf(stderr, "live_stream_bench: %s: %s\n", v.c_str(), r.error.c_str());
      return 1;
    }
    frame_p50_ms.push_back(r.latency_p50_us / 1e3);
    frame_p99_ms.push_back(r.latency_p99_us / 1e3);
    for (const auto& src : r.sources) admitted += src.frames, dropped += src.dropped;
    const std::string name = std::filesystem::path(v).stem().string();
    std::printf("  %-22s %3d frames sent, %3llu run", name.c_str(), server.sent(),
                static_cast<unsigned long long>(r.frames_total));
    for (size_t i = before; i < g_arrivals.size(); ++i) {
      const Arrival& a = g_arrivals[i];
      const double wait_s = a.media_s - a.event.stroke_end_s;
      const double ms = (a.arrival_ns - a.capture_ns) / 1e6 + wait_s * 1e3;
      event_ms.push_back(ms);
      wait_ms.push_back(wait_s * 1e3);
      right += name.find("_" + a.event.direction + "_") != std::string::npos;
      std::printf("  %s %.0f ms (wait %.0f)", a.event.direction.c_str(), ms, wait_s * 1e3);
    }
    std::printf("\n");
  }
  std::printf(
      "events %zu (%d in the video's direction); capture -> event latency p50 %.0f ms, p99 %.0f "
      "ms, of which the detector's wait after the stroke p50 %.0f ms; per-frame latency p50 %.1f "
      "ms (median over videos), p99 %.1f ms (worst video); frames admitted %llu, dropped %llu\n",
      event_ms.size(), right, percentile(event_ms, 0.5), percentile(event_ms, 0.99),
      percentile(wait_ms, 0.5), percentile(frame_p50_ms, 0.5),
      frame_p99_ms.empty() ? 0 : *std::max_element(frame_p99_ms.begin(), frame_p99_ms.end()),
      static_cast<unsigned long long>(admitted), static_cast<unsigned long long>(dropped));
  return 0;
}
