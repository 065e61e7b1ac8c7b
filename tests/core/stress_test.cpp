// Random DAGs: random fan-in/fan-out, serial/parallel nodes, random delays, frames in flight,
// thread counts and drop_oldest edges. Every sink must see every frame exactly once, in order
// (less the frames counted as dropped on its edge), and no graph may hang.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/scheduler.hpp"
#include "tests/core/test_nodes.hpp"

namespace hf::test {
namespace {

struct RandomGraph {
  std::string yaml;
  int64_t frames = 0;
  std::vector<std::string> sinks;
};

RandomGraph make_random_graph(std::mt19937& rng) {
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  RandomGraph g;
  g.frames = pick(20, 80);
  std::ostringstream y;
  y << "graph: random\nscheduler: { threads: " << pick(1, 2) << ", max_in_flight: " << pick(1, 6)
    << " }\nnodes:\n";
  std::vector<std::string> producers;
  const int sources = pick(1, 2);
  for (int s = 0; s < sources; ++s) {
    y << "  - { id: s" << s << ", type: test_source, params: { frames: " << g.frames
      << ", width: 4, height: 4 }";
    if (pick(0, 3) == 0) y << ", max_in_flight: " << pick(1, 4);
    y << " }\n";
    producers.push_back("s" + std::to_string(s) + ".image");
  }
  std::vector<int> consumers(producers.size(), 0);
  const int inner = pick(1, 12);
  const char* single[] = {"identity", "serial_identity", "test_random_delay", "test_serial_delay"};
  for (int i = 0; i < inner; ++i) {
    const std::string id = "n" + std::to_string(i);
    auto input = [&]() {
      const int k = pick(0, static_cast<int>(producers.size()) - 1);
      ++consumers[k];
      return producers[k];
    };
    if (pick(0, 3) == 0 && producers.size() >= 2) {
      y << "  - { id: " << id << ", type: test_join2, inputs: { a: " << input()
        << ", b: " << input() << " } }\n";
    } else {
      const std::string type = single[pick(0, 3)];
      y << "  - { id: " << id << ", type: " << type << ", inputs: { in: " << input() << " }";
      if (type.find("delay") != std::string::npos)
        y << ", params: { max_us: " << pick(0, 200) << ", seed: " << pick(0, 1000)
          << ", spin: " << (pick(0, 1) ? "true" : "false") << " }";
      y << " }\n";
    }
    producers.push_back(id + ".out");
    consumers.push_back(0);
  }
  // A sink on every output nobody reads, and on a few random ones (fan-out).
  int k = 0;
  for (size_t p = 0; p < producers.size(); ++p) {
    if (consumers[p] > 0 && pick(0, 4) != 0) continue;
    const std::string id = "sink" + std::to_string(k++);
    const bool drop = pick(0, 5) == 0;
    y << "  - { id: " << id << ", type: test_recorder, params: { work_us: " << pick(0, 100)
      << " }, inputs: { in: ";
    if (drop)
      y << "{ from: " << producers[p] << ", overflow: drop_oldest, capacity: " << pick(1, 3)
        << " }";
    else
      y << producers[p];
    y << " } }\n";
    g.sinks.push_back(id);
  }
  g.yaml = y.str();
  return g;
}

TEST(Stress, TwoHundredRandomGraphsDeliverEveryFrame) {
  std::mt19937 rng(20261213);
  for (int trial = 0; trial < 200; ++trial) {
    const RandomGraph rg = make_random_graph(rng);
    SCOPED_TRACE("trial " + std::to_string(trial) + "\n" + rg.yaml);
    const ValidGraph g = graph_from_yaml(rg.yaml);
    Scheduler s(g, {});
    const RunReport r = with_timeout([&] { return s.run(); }, 30);
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_EQ(r.frames_total, static_cast<uint64_t>(rg.frames));
    for (const auto& id : rg.sinks) {
      const auto& frames = node_as<Recorder>(s, id).frames;
      const uint64_t drops = drops_of(r, id);
      ASSERT_EQ(frames.size() + drops, static_cast<uint64_t>(rg.frames)) << id;
      for (size_t i = 1; i < frames.size(); ++i) ASSERT_LT(frames[i - 1], frames[i]) << id;
      if (drops == 0) {
        for (size_t i = 0; i < frames.size(); ++i)
          ASSERT_EQ(frames[i], static_cast<int64_t>(i)) << id;
      }
    }
  }
}

// Random DAGs of image pass-throughs, probes and stamps that take their input where the graph
// lets them (ProcessContext::take): a stamp writes pixel (0, 0) of the image it gets, and no probe
// may ever see that write, whatever the topology, thread count or frames in flight. The probes
// and stamps are ordered after random earlier probes (so some stamps are their image's last
// reader and take it, others copy).
TEST(Stress, TakenInputsAreNeverSeenByAnotherReader) {
  std::mt19937 rng(20261221);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  int taken = 0, copied = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int frames = pick(20, 60);
    std::ostringstream y;
    y << "graph: take\nscheduler: { threads: " << pick(1, 2) << ", max_in_flight: " << pick(1, 6)
      << " }\nnodes:\n"
      << "  - { id: src, type: test_source, params: { frames: " << frames
      << ", width: 4, height: 4, pattern: black } }\n";
    std::vector<std::string> images{"src.image"}, tokens;
    std::vector<std::string> probes, stamps;
    const char* pass[] = {"identity", "test_random_delay"};
    const int inner = pick(2, 10);
    for (int i = 0; i < inner; ++i) {
      const std::string id = "n" + std::to_string(i);
      const std::string image = images[pick(0, static_cast<int>(images.size()) - 1)];
      const int kind = pick(0, 2);
      if (kind == 0) {  // a pass-through (shares the packet: a take of its output must copy)
        y << "  - { id: " << id << ", type: " << pass[pick(0, 1)] << ", inputs: { in: " << image
          << " } }\n";
        images.push_back(id + ".out");
        continue;
      }
      const bool ordered = !tokens.empty() && pick(0, 1);
      const std::string after = ordered ? tokens[pick(0, static_cast<int>(tokens.size()) - 1)] : "";
      if (kind == 1) {
        y << "  - { id: " << id << ", type: test_pixel_probe, inputs: { image: " << image
          << (ordered ? ", also: " + after : "") << " }, params: { work_us: " << pick(0, 50)
          << " } }\n";
        probes.push_back(id);
        tokens.push_back(id + ".done");
      } else {
        y << "  - { id: " << id << ", type: test_stamp, inputs: { image: " << image
          << (ordered ? ", after: " + after : "") << " } }\n";
        stamps.push_back(id);
      }
    }
    const std::string yaml = y.str();
    SCOPED_TRACE("trial " + std::to_string(trial) + "\n" + yaml);
    if (stamps.empty() && probes.empty()) continue;
    const ValidGraph g = graph_from_yaml(yaml);
    Scheduler s(g, {});
    const RunReport r = with_timeout([&] { return s.run(); }, 30);
    ASSERT_TRUE(r.error.empty()) << r.error;
    for (const auto& id : probes) {
      EXPECT_EQ(node_as<PixelProbe>(s, id).seen.load(), frames) << id;
      EXPECT_EQ(node_as<PixelProbe>(s, id).altered.load(), 0) << id;
    }
    for (const auto& id : stamps) {
      const int t = node_as<Stamp>(s, id).taken.load();
      taken += t;
      copied += frames - t;
    }
  }
  EXPECT_GT(taken, 0);  // both ways were exercised
  EXPECT_GT(copied, 0);
}

}  // namespace
}  // namespace hf::test
