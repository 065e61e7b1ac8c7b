// dataset_source: preloading (parallel decode into memory) gives exactly the frames of decoding
// frame by frame, honours `frames` and `loop`, and refuses a sequence over its memory limit.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "core/error.hpp"
#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/render_dataset.hpp"

namespace hf::synth {
namespace {

std::filesystem::path make_dataset(const std::string& name, const std::string& frames) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  EXPECT_EQ(
      render_dataset({"rgbd", "occlusion_1", dir.string(), "--frames", frames, "--seed", "3"}), 0);
  return dir;
}

// Steps both runners to the end and requires identical pixels (NORM_INF = 0) on every port.
void expect_same_stream(NodeRunner& a, NodeRunner& b, int expected_frames) {
  int frames = 0;
  for (;;) {
    const bool sa = a.step();
    const bool sb = b.step();
    ASSERT_EQ(sa, sb) << "frame " << frames;
    if (!sa) break;
    for (const char* port : {"color", "depth", "mask"}) {
      const cv::Mat& ma = a.output(port).get<cv::Mat>();
      const cv::Mat& mb = b.output(port).get<cv::Mat>();
      ASSERT_EQ(ma.type(), mb.type()) << port;
      ASSERT_EQ(ma.size(), mb.size()) << port;
      EXPECT_EQ(cv::norm(ma, mb, cv::NORM_INF), 0) << port << " frame " << frames;
    }
    EXPECT_TRUE(a.output("left").empty());
    EXPECT_TRUE(b.output("left").empty());
    EXPECT_EQ(a.output("truth").get<GroundTruth>().frame,
              b.output("truth").get<GroundTruth>().frame);
    ++frames;
  }
  EXPECT_EQ(frames, expected_frames);
}

TEST(DatasetSource, PreloadGivesTheFramesOfDecodingFrameByFrame) {
  const auto dir = make_dataset("handflow_dataset_preload", "5");
  const std::string base = "type: dataset_source\nparams: { dir: \"" + dir.string() + "\"";
  {
    NodeRunner plain(base + " }");
    NodeRunner pre(base + ", preload: true, decode_threads: 3 }");
    expect_same_stream(plain, pre, 5);
  }
  {  // `frames` shorter than the sequence, one decoding thread
    NodeRunner plain(base + ", frames: 2 }");
    NodeRunner pre(base + ", frames: 2, preload: true, decode_threads: 1 }");
    expect_same_stream(plain, pre, 2);
  }
  {  // `loop` replays the preloaded frames again (12 = 2 rounds + 2)
    NodeRunner plain(base + ", frames: 12, loop: true }");
    NodeRunner pre(base + ", frames: 12, loop: true, preload: true, decode_threads: 0 }");
    expect_same_stream(plain, pre, 12);
  }
  std::filesystem::remove_all(dir);
}

TEST(DatasetSource, PreloadOverTheMemoryLimitIsAnErrorNamingIt) {
  const auto dir = make_dataset("handflow_dataset_preload_limit", "3");
  // 640x480 colour + 16-bit depth + mask is about 1.8 MiB a frame: 3 frames exceed 2 MiB
  NodeRunner r("type: dataset_source\nparams: { dir: \"" + dir.string() +
               "\", preload: true, max_preload_mb: 2 }");
  try {
    r.step();
    ADD_FAILURE() << "no error";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("max_preload_mb"), std::string::npos) << e.what();
  }
  // within the limit it loads
  NodeRunner ok("type: dataset_source\nparams: { dir: \"" + dir.string() +
                "\", preload: true, max_preload_mb: 16 }");
  EXPECT_TRUE(ok.step());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hf::synth
