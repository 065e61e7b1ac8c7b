// Backpressure keeps memory flat: 100,000 frames of 640x480 through a slow sink.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/profiler.hpp"
#include "core/scheduler.hpp"
#include "tests/core/test_nodes.hpp"

namespace hf::test {
namespace {

TEST(Memory, HundredThousandFramesThroughSlowSinkKeepRssFlat) {
  const ValidGraph g = graph_from_yaml(R"(
graph: memory
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - { id: src, type: test_source, params: { frames: 100000, width: 640, height: 480, pattern: black } }
  - { id: work, type: identity, inputs: { in: src.image } }
  - { id: sink, type: null_sink, inputs: { in: work.out }, params: { work_us: 20 } }
)");
  Scheduler s(g, {});
  const double start_mb = current_rss_mb();
  std::atomic<bool> done{false};
  double peak_mb = start_mb;
  std::thread sampler([&] {  // VmHWM is process-wide, so sample VmRSS during the run instead
    while (!done) {
      peak_mb = std::max(peak_mb, current_rss_mb());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const RunReport r = s.run();
  done = true;
  sampler.join();
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.frames_total, 100000u);
  EXPECT_LE(r.max_frames_in_flight, 4);
  // Four 900 KB frames in flight plus allocator slack; a leak of one frame per 1000 would be 90 MB.
  EXPECT_LT(peak_mb - start_mb, 50.0) << "start " << start_mb << " MB, peak " << peak_mb << " MB";
  RecordProperty("rss_growth_mb", std::to_string(peak_mb - start_mb));
}

}  // namespace
}  // namespace hf::test
