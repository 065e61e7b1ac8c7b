// Scheduler behaviour: order, joins, feedback, backpressure, drops, errors, end of stream.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "core/profiler.hpp"
#include "core/scheduler.hpp"
#include "nodes/generic/null_sink.hpp"
#include "tests/core/test_nodes.hpp"

namespace hf::test {
namespace {

TEST(Scheduler, ParallelStageWithRandomDelaysFeedsSerialSinkInOrder) {
  const ValidGraph g = graph_from_yaml(R"(
graph: order
scheduler: { threads: 2, max_in_flight: 8 }
nodes:
  - { id: src, type: test_source, params: { frames: 300, width: 8, height: 8 } }
  - { id: work, type: test_random_delay, inputs: { in: src.image }, params: { max_us: 300 } }
  - { id: sink, type: test_recorder, inputs: { in: work.out } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  const auto& frames = node_as<Recorder>(s, "sink").frames;
  ASSERT_EQ(frames.size(), 300u);
  for (int64_t i = 0; i < 300; ++i) ASSERT_EQ(frames[i], i);
  EXPECT_EQ(r.frames_total, 300u);
}

// A slow frame in a parallel sink lets many later frames finish first: the live frames span far
// more indices than there are credits, and the frame table has to grow while frames are in it.
TEST(Scheduler, SlowFrameInParallelSinkWhileLaterFramesFinish) {
  const ValidGraph g = graph_from_yaml(R"(
graph: span
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 400, width: 8, height: 8 } }
  - { id: a, type: test_random_delay, inputs: { in: src.image },
      params: { max_us: 20, spin: true, slow_every: 150, slow_us: 30000 } }
  - { id: b, type: test_random_delay, inputs: { in: src.image }, params: { max_us: 20, seed: 3 } }
)");
  Scheduler s(g, {});
  for (uint64_t run = 1; run <= 2; ++run) {  // the second run starts with the grown table
    const RunReport r = with_timeout([&] { return s.run(); });
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.frames_total, 400u * run);  // the report counts over the scheduler's runs
    for (const auto& n : r.nodes) EXPECT_EQ(n.calls, 400u * run) << n.id;
    EXPECT_LE(r.max_frames_in_flight, 4 + 2);
  }
}

// A node asking for the flush frame gets one more call after the last frame, with every input
// empty and the last frame's media time, and what it emits there reaches the sinks.
TEST(Scheduler, FlushFrameFollowsTheLastFrameOnlyWhenAskedFor) {
  const std::string yaml = R"(
graph: flush
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 50, width: 8, height: 8 } }
  - { id: work, type: test_random_delay, inputs: { in: src.image }, params: { max_us: 100 } }
  - { id: count, type: test_flush_counter, inputs: { in: work.out } }
  - { id: sink, type: test_recorder, inputs: { in: count.count } }
)";
  {
    Scheduler s(graph_from_yaml(yaml), {});
    const RunReport r = with_timeout([&] { return s.run(); });
    ASSERT_TRUE(r.error.empty()) << r.error;
    const auto& c = node_as<FlushCounter>(s, "count");
    EXPECT_EQ(c.seen, 50);
    EXPECT_EQ(c.flushed_at, 50);
    EXPECT_NEAR(c.flush_media_time, 49 / 30.0, 1e-9);
    const auto& rec = node_as<Recorder>(s, "sink");
    ASSERT_EQ(rec.frames.size(), 51u);
    EXPECT_EQ(rec.frames.back(), 50);
    EXPECT_EQ(rec.empty_frames.size(), 50u);  // the count only on the flush frame
    EXPECT_EQ(r.frames_total, 51u);
    EXPECT_EQ(r.frames, 50u);        // statistics leave the flush frame out
    for (const auto& n : r.nodes) {  // nothing to work on: not called on the flush frame
      if (n.id == "work") {
        EXPECT_EQ(n.calls, 50u);
      }
    }
  }
  {  // --frames stops the stream early: the flush frame follows the last frame run
    RunOptions o;
    o.max_frames = 20;
    Scheduler s(graph_from_yaml(yaml), o);
    ASSERT_TRUE(with_timeout([&] { return s.run(); }).error.empty());
    EXPECT_EQ(node_as<FlushCounter>(s, "count").flushed_at, 20);
  }
  {  // an error stops the graph without a flush frame
    std::string failing = yaml;
    failing.replace(failing.find("test_random_delay"), 17, "test_fail_on");
    failing.replace(failing.find("{ max_us: 100 }"), 15, "{ fail_at: 10 }");
    Scheduler s(graph_from_yaml(failing), {});
    EXPECT_FALSE(with_timeout([&] { return s.run(); }).error.empty());
    EXPECT_EQ(node_as<FlushCounter>(s, "count").flushed_at, -1);
  }
  {  // without a flush node there is no extra frame
    std::string plain = yaml;
    plain.replace(plain.find("test_flush_counter"), 18, "test_serial_delay");
    plain.replace(plain.find("count.count"), 11, "count.out");
    Scheduler s(graph_from_yaml(plain), {});
    const RunReport r = with_timeout([&] { return s.run(); });
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.frames_total, 50u);
    EXPECT_EQ(node_as<Recorder>(s, "sink").frames.size(), 50u);
  }
}

TEST(Scheduler, ParallelNodeRunsFramesConcurrentlySerialNodeDoesNot) {
  const ValidGraph g = graph_from_yaml(R"(
graph: concurrent
scheduler: { threads: 2, max_in_flight: 8 }
nodes:
  - { id: src, type: test_source, params: { frames: 60, width: 8, height: 8 } }
  - { id: par, type: test_concurrency_probe, inputs: { in: src.image }, params: { parallel: true } }
  - { id: ser, type: test_serial_concurrency_probe, inputs: { in: par.out } }
  - { id: sink, type: null_sink, inputs: { in: ser.out } }
)");
  ConcurrencyProbe::reset();
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(ConcurrencyProbe::peak_parallel.load(), 2);
  EXPECT_EQ(ConcurrencyProbe::peak_serial.load(), 1);
}

TEST(Scheduler, JoinPairsEveryFrameExactlyOnceAcrossSourcesOfDifferentSpeeds) {
  const ValidGraph g = graph_from_yaml(R"(
graph: join
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: fast, type: test_source, params: { frames: 200, width: 4, height: 4 } }
  - { id: slow_src, type: test_source, params: { frames: 200, width: 4, height: 4 } }
  - { id: slow, type: test_random_delay, inputs: { in: slow_src.image }, params: { max_us: 400 } }
  - { id: join, type: test_join2, inputs: { a: fast.image, b: slow.out } }
  - { id: sink, type: null_sink, inputs: { in: join.out } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  const auto& pairs = node_as<Join2>(s, "join").pairs;
  ASSERT_EQ(pairs.size(), 200u);
  for (size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i][0], static_cast<int64_t>(i));
    EXPECT_EQ(pairs[i][1], pairs[i][0]);
    EXPECT_EQ(pairs[i][2], pairs[i][0]);
  }
}

TEST(Scheduler, SourcesOfDifferentLengthsEndAtTheShorter) {
  const ValidGraph g = graph_from_yaml(R"(
graph: lengths
nodes:
  - { id: a, type: test_source, params: { frames: 50, width: 4, height: 4 } }
  - { id: b, type: test_source, params: { frames: 80, width: 4, height: 4 } }
  - { id: join, type: test_join2, inputs: { a: a.image, b: b.image } }
  - { id: sink, type: test_recorder, inputs: { in: join.out } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  const auto& frames = node_as<Recorder>(s, "sink").frames;
  // Frames b admitted beyond a's end complete with a's outputs empty; none is lost or hangs.
  ASSERT_GE(frames.size(), 50u);
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i], static_cast<int64_t>(i));
  for (int64_t f : node_as<Recorder>(s, "sink").empty_frames) EXPECT_GE(f, 50);
}

TEST(Scheduler, PrevFeedbackReadsThePreviousFrame) {
  const ValidGraph g = graph_from_yaml(R"(
graph: feedback
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 100, width: 4, height: 4 } }
  - { id: work, type: test_random_delay, inputs: { in: src.image }, params: { max_us: 200 } }
  - { id: acc, type: test_accumulate, inputs: { tick: work.out, prev: acc.sum@prev } }
  - { id: log, type: jsonl_writer, inputs: { in: acc.sum }, params: { path: sums.jsonl } }
)");
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / "handflow-feedback-test";
  std::filesystem::remove_all(o.out_dir);
  Scheduler s(g, o);
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(s.close().empty());
  std::ifstream in(o.out_dir / "sums.jsonl");
  std::string line;
  int64_t expect = 1;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["value"].get<int64_t>(), expect) << line;
    EXPECT_EQ(j["frame"].get<int64_t>(), expect - 1);
    ++expect;
  }
  EXPECT_EQ(expect, 101);
}

TEST(Scheduler, MaxInFlightBoundsFramesBetweenSourceAndSink) {
  InFlight::reset();
  const ValidGraph g = graph_from_yaml(R"(
graph: bounded
scheduler: { threads: 2, max_in_flight: 2 }
nodes:
  - { id: src, type: test_counting_source, params: { frames: 300 } }
  - { id: a, type: test_random_delay, inputs: { in: src.value }, params: { max_us: 300 } }
  - { id: b, type: test_random_delay, inputs: { in: a.out }, params: { max_us: 300, seed: 7 } }
  - { id: sink, type: test_counting_sink, inputs: { in: b.out } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.frames_total, 300u);
  EXPECT_LE(InFlight::peak.load(), 2);
  EXPECT_GE(InFlight::peak.load(), 1);
  EXPECT_LE(r.max_frames_in_flight, 2);
  EXPECT_EQ(InFlight::now.load(), 0);
}

TEST(Scheduler, DropOldestLiveSourceCountsEveryDrop) {
  const ValidGraph g = graph_from_yaml(R"(
graph: live
scheduler: { threads: 2, max_in_flight: 1 }
nodes:
  - { id: cam, type: test_source, params: { frames: 400, width: 8, height: 8, fps: 2000, live: true },
      queue_capacity: 2 }
  - { id: sink, type: test_recorder, inputs: { in: cam.image }, params: { work_us: 20000 } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.sources.size(), 1u);
  const SourceReport& src = r.sources[0];
  EXPECT_EQ(src.overflow, "drop_oldest");
  // The sink's 20 ms a frame is 40 camera periods: drops stay certain even when a loaded machine
  // slows the camera thread tenfold.
  EXPECT_GT(src.dropped, 0u);
  // Every captured frame was either admitted or dropped; the ring may end with up to
  // queue_capacity frames that the stream never took because the camera stopped first.
  const auto& frames = node_as<Recorder>(s, "sink").frames;
  EXPECT_EQ(frames.size(), src.frames);
  EXPECT_EQ(src.frames + src.dropped, 400u);
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i], static_cast<int64_t>(i));
}

TEST(Scheduler, BlockPolicyLosesNothingWithSlowSink) {
  const ValidGraph g = graph_from_yaml(R"(
graph: block
scheduler: { threads: 2, max_in_flight: 2 }
nodes:
  - { id: src, type: test_source, params: { frames: 100, width: 8, height: 8 } }
  - { id: sink, type: test_recorder, inputs: { in: src.image }, params: { work_us: 300 } }
)");
  Scheduler s(g, {});
  const RunReport r = s.run();
  EXPECT_EQ(node_as<Recorder>(s, "sink").frames.size(), 100u);
  EXPECT_EQ(r.sources[0].dropped, 0u);
}

TEST(Scheduler, DropOldestEdgeSkipsStaleFramesAndCountsThem) {
  const ValidGraph g = graph_from_yaml(R"(
graph: edge_drop
scheduler: { threads: 2, max_in_flight: 8 }
nodes:
  - { id: src, type: test_source, params: { frames: 300, width: 8, height: 8 } }
  - { id: fast, type: test_recorder, inputs: { in: src.image } }
  - { id: slow, type: test_recorder, params: { work_us: 3000 },
      inputs: { in: { from: src.image, overflow: drop_oldest, capacity: 1 } } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(node_as<Recorder>(s, "fast").frames.size(), 300u);
  const auto& slow = node_as<Recorder>(s, "slow").frames;
  const uint64_t drops = drops_of(r, "slow");
  // While the slow node works 3 ms on a frame, the source admits up to 7 more (8 in flight) in
  // microseconds each: drops are certain unless the source is stalled for the whole run.
  EXPECT_GT(drops, 0u);
  EXPECT_EQ(slow.size() + drops, 300u);
  for (size_t i = 1; i < slow.size(); ++i) EXPECT_LT(slow[i - 1], slow[i]);
}

TEST(Scheduler, NodeErrorStopsGraphNamesNodeAndFrameAndFlushesSinks) {
  const ValidGraph g = graph_from_yaml(R"(
graph: failing
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 1000000, width: 8, height: 8 } }
  - { id: bad, type: test_fail_on, inputs: { in: src.image }, params: { fail_at: 17 } }
  - { id: sink, type: test_recorder, inputs: { in: bad.out } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); }, 30);
  EXPECT_NE(r.error.find("node 'bad' (test_fail_on) failed on frame 17: injected failure"),
            std::string::npos)
      << r.error;
  EXPECT_EQ(r.error_node, "bad");  // also apart, for tools (the Python API's NodeError)
  EXPECT_EQ(r.error_frame, 17);
  const auto& frames = node_as<Recorder>(s, "sink").frames;
  ASSERT_GE(frames.size(), 17u);  // everything before the failing frame reached the sink
  for (int64_t i = 0; i < 17; ++i) EXPECT_EQ(frames[i], i);
  EXPECT_LT(r.frames_total, 1000u);
  EXPECT_TRUE(s.close().empty());
}

TEST(Scheduler, RequestStopDrainsAndEndsTheStream) {
  const ValidGraph g = graph_from_yaml(R"(
graph: stoppable
nodes:
  - { id: src, type: test_source, params: { frames: 100000000, width: 8, height: 8 } }
  - { id: sink, type: test_recorder, inputs: { in: src.image }, params: { work_us: 100 } }
)");
  Scheduler s(g, {});
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    s.request_stop();
  });
  const RunReport r = with_timeout([&] { return s.run(); }, 30);
  stopper.join();
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.error.empty());
  EXPECT_TRUE(r.error_node.empty());
  EXPECT_EQ(r.error_frame, -1);
  EXPECT_EQ(node_as<Recorder>(s, "sink").frames.size(), r.frames_total);
}

TEST(Scheduler, SecondRunResetsNodes) {
  const ValidGraph g = graph_from_yaml(R"(
graph: rerun
nodes:
  - { id: src, type: test_source, params: { frames: 20, width: 4, height: 4 } }
  - { id: sink, type: null_sink, inputs: { in: src.image } }
)");
  Scheduler s(g, {});
  s.run();
  EXPECT_EQ(node_as<nodes::NullSink>(s, "sink").received(), 20);
  s.run();
  EXPECT_EQ(node_as<nodes::NullSink>(s, "sink").received(), 20);
}

TEST(Scheduler, WarmupFramesAreLeftOutOfTheStatistics) {
  const ValidGraph g = graph_from_yaml(R"(
graph: warm
nodes:
  - { id: src, type: test_source, params: { frames: 100, width: 4, height: 4 } }
  - { id: sink, type: null_sink, inputs: { in: src.image } }
)");
  RunOptions o;
  o.warmup = 10;
  o.max_frames = 50;
  Scheduler s(g, o);
  const RunReport r = s.run();
  EXPECT_EQ(r.frames_total, 60u);
  EXPECT_EQ(r.frames, 50u);
}

TEST(Scheduler, ChromeTraceHasOneSlicePerNodeCallWithFrameIndex) {
  const ValidGraph g = graph_from_yaml(R"(
graph: traced
scheduler: { threads: 2 }
nodes:
  - { id: src, type: test_source, params: { frames: 30, width: 4, height: 4 } }
  - { id: work, type: identity, inputs: { in: src.image }, params: { work_us: 100 } }
  - { id: sink, type: null_sink, inputs: { in: work.out } }
)");
  RunOptions o;
  o.trace = true;
  Scheduler s(g, o);
  s.run();
  const auto path = std::filesystem::temp_directory_path() / "handflow-trace-test.json";
  s.write_trace(path);
  std::ifstream in(path);
  const auto j = nlohmann::json::parse(in);
  std::map<std::string, std::set<int64_t>> frames;
  for (const auto& e : j["traceEvents"])
    if (e["ph"] == "X")
      frames[e["name"].get<std::string>()].insert(e["args"]["frame"].get<int64_t>());
  for (const char* id : {"src", "work", "sink"}) EXPECT_EQ(frames[id].size(), 30u) << id;
}

// a -> bad -> b are parallel nodes that each read only the one before: the scheduler runs them in
// one task (fusion). Each must still be counted, timed and named in errors on its own.
TEST(Scheduler, FusedParallelChainCountsEachNodeAndNamesTheFailingOne) {
  const char* yaml = R"(
graph: fused
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 2000, width: 8, height: 8 } }
  - { id: a, type: identity, inputs: { in: src.image } }
  - { id: bad, type: test_fail_on, inputs: { in: a.out }, params: { fail_at: FAIL } }
  - { id: b, type: identity, inputs: { in: bad.out }, params: { work_us: 5 } }
  - { id: sink, type: test_recorder, inputs: { in: b.out } }
)";
  auto with_fail = [&](int at) {
    std::string y = yaml;
    y.replace(y.find("FAIL"), 4, std::to_string(at));
    return graph_from_yaml(y);
  };
  {
    Scheduler s(with_fail(1000000), {});
    const RunReport r = with_timeout([&] { return s.run(); }, 30);
    ASSERT_TRUE(r.error.empty()) << r.error;
    for (const auto& n : r.nodes) EXPECT_EQ(n.calls, 2000u) << n.id;
    const auto& frames = node_as<Recorder>(s, "sink").frames;
    ASSERT_EQ(frames.size(), 2000u);
    for (int64_t i = 0; i < 2000; ++i) EXPECT_EQ(frames[i], i);
    for (const auto& n : r.nodes) {
      // Sub-2-us nodes are timed on a sample of calls; one with 5 us of work on every call (a
      // busy wait: never under 2 us, however loaded the machine).
      if (n.id == "b") {
        EXPECT_EQ(n.timed_calls, 2000u);
      }
      // The pass-through is timed on its first 16 calls, then 1 in 8; a call the OS preempts
      // (>= 2 us) returns it to timing every call for 16 more, so the count is bounded, not
      // fixed: only a call preempted in every window of 16 would time all 2000.
      if (n.id == "a") {
        EXPECT_GE(n.timed_calls, 16u);
        EXPECT_LT(n.timed_calls, 2000u);
      }
    }
  }
  {
    Scheduler s(with_fail(17), {});
    const RunReport r = with_timeout([&] { return s.run(); }, 30);
    EXPECT_NE(r.error.find("node 'bad' (test_fail_on) failed on frame 17"), std::string::npos)
        << r.error;
    const auto& frames = node_as<Recorder>(s, "sink").frames;
    ASSERT_GE(frames.size(), 17u);
    for (int64_t i = 0; i < 17; ++i) EXPECT_EQ(frames[i], i);
  }
}

// Taking an input (ProcessContext::take, writable_mat): granted only to the frame's last reader.
// Here every other reader of src.image (the probe) is the stamp's ancestor, so each frame's image
// is drawn on in place, and the probe never sees the stamp's write.
TEST(Scheduler, LastReaderTakesItsInputWithoutACopy) {
  const ValidGraph g = graph_from_yaml(R"(
graph: take
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 200, width: 16, height: 8, pattern: black } }
  - { id: probe, type: test_pixel_probe, inputs: { image: src.image }, params: { work_us: 50 } }
  - { id: stamp, type: test_stamp, inputs: { image: src.image, after: probe.done } }
  - { id: check, type: test_pixel_probe, inputs: { image: stamp.image } }
)");
  Scheduler s(g, {});
  const RunReport r = with_timeout([&] { return s.run(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(node_as<Stamp>(s, "stamp").taken.load(), 200);
  EXPECT_EQ(node_as<PixelProbe>(s, "probe").altered.load(), 0);
  EXPECT_EQ(node_as<PixelProbe>(s, "check").altered.load(), 200);  // the stamp's output
}

// A reader that may run alongside (a sibling, not an ancestor) or an @prev reader (which gets the
// value in the next frame) rules the take out: the stamp copies, and no reader sees its write.
TEST(Scheduler, NoTakeWhileAnotherReaderMayStillSeeTheValue) {
  for (const char* probe_input : {"src.image", "src.image@prev, also: check.done"}) {
    const ValidGraph g = graph_from_yaml(std::string(R"(
graph: take
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 200, width: 16, height: 8, pattern: black } }
  - { id: stamp, type: test_stamp, inputs: { image: src.image } }
  - { id: probe, type: test_pixel_probe, inputs: { image: )") +
                                         probe_input + R"( },
      params: { work_us: 50 } }
  - { id: check, type: test_pixel_probe, inputs: { image: stamp.image } }
)");
    Scheduler s(g, {});
    const RunReport r = with_timeout([&] { return s.run(); });
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(node_as<Stamp>(s, "stamp").taken.load(), 0) << probe_input;
    EXPECT_GE(node_as<PixelProbe>(s, "probe").seen.load(), 199) << probe_input;
    EXPECT_EQ(node_as<PixelProbe>(s, "probe").altered.load(), 0) << probe_input;
    EXPECT_EQ(node_as<PixelProbe>(s, "check").altered.load(), 200) << probe_input;
  }
}

// Where the graph grants the take, a value another packet or Mat header still shares is copied.
TEST(Scheduler, SharedValueIsCopiedEvenWhereATakeIsGranted) {
  {  // the delay re-emits src's packet: src.image and delay.out share one value
    const ValidGraph g = graph_from_yaml(R"(
graph: take
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 100, width: 16, height: 8, pattern: black } }
  - { id: delay, type: test_random_delay, inputs: { in: src.image }, params: { max_us: 20 } }
  - { id: stamp, type: test_stamp, inputs: { image: delay.out } }
)");
    Scheduler s(g, {});
    const RunReport r = with_timeout([&] { return s.run(); });
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(node_as<Stamp>(s, "stamp").taken.load(), 0);
  }
  // The NodeRunner holds the inputs for one step: a Mat only its packet holds is taken; one the
  // test keeps (another header on the pixels) is copied and stays as it was.
  NodeRunner runner("type: test_stamp");
  runner.set("image", cv::Mat(8, 16, CV_8UC3, cv::Scalar::all(0)));
  ASSERT_TRUE(runner.step());
  EXPECT_EQ(dynamic_cast<Stamp&>(runner.node()).taken.load(), 1);
  const cv::Mat kept(8, 16, CV_8UC3, cv::Scalar::all(0));
  runner.set("image", kept);
  ASSERT_TRUE(runner.step());
  EXPECT_EQ(dynamic_cast<Stamp&>(runner.node()).taken.load(), 1);
  EXPECT_EQ(kept.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(runner.output("image").get<cv::Mat>().at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace hf::test
