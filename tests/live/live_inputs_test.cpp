// video_source's live inputs through the `handflow` binary: a GStreamer pipeline (gst:...) gives
// its frames, a pipeline that is not live is read like a file (none dropped), and the bad cases
// (an element that does not exist, no appsink, a bad fourcc, a camera that is not there) are
// clear errors that write nothing.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/videoio/registry.hpp>

#include "tests/e2e/cli_support.hpp"

namespace {

using hf::e2e::Result;
using hf::e2e::run;

class LiveInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    // The scripts install the GStreamer base plugins; Debian's OpenCV has the backend. Without
    // them the feature is missing, which in CI is a failure.
    if (!cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER)) {
      if (std::getenv("CI")) FAIL() << "this OpenCV has no GStreamer backend";
      GTEST_SKIP() << "this OpenCV has no GStreamer backend";
    }
    dir_ = hf::e2e::fresh_test_dir("handflow-live-inputs");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // A graph of one video_source with `params` and a JSONL writer of its frames.
  std::string graph(const std::string& params) {
    const auto p = dir_ / "g.yaml";
    std::ofstream(p) << "graph: live_inputs\nnodes:\n  - id: camera\n    type: video_source\n"
                        "    params: "
                     << params
                     << "\n  - id: log\n    type: jsonl_writer\n    inputs: { in: camera.image }\n"
                        "    params: { path: frames.jsonl }\n";
    return p.string();
  }
  std::string out() const { return (dir_ / "out").string(); }
  std::filesystem::path dir_;
};

TEST_F(LiveInputs, GstPipelineGivesEveryFrame) {
  const std::string g = graph(
      "{ uri: \"gst:videotestsrc num-buffers=30 ! video/x-raw,width=160,height=120 ! "
      "videoconvert ! appsink\" }");
  const Result r = run("run " + g + " --out " + out());
  ASSERT_EQ(r.code, 0) << r.out;
  // videotestsrc is not a live element: read at the graph's pace, nothing dropped.
  EXPECT_EQ(hf::e2e::count_lines(dir_ / "out" / "frames.jsonl"), 30) << r.out;
  EXPECT_EQ(r.out.find("dropped"), std::string::npos) << r.out;
  EXPECT_NE(hf::e2e::read_text(dir_ / "out" / "frames.jsonl").find("\"cols\":160,\"rows\":120"),
            std::string::npos);
}

TEST_F(LiveInputs, BadPipelinesFourccAndCamerasAreClearErrors) {
  Result r = run("run " +
                 graph("{ uri: \"gst:videotestsrc num-buffers=3 ! no_such_element ! "
                       "videoconvert ! appsink\" }") +
                 " --out " + out());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("cannot open GStreamer pipeline 'videotestsrc num-buffers=3 ! "
                       "no_such_element"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "frames.jsonl"));
  r = run("validate " + graph("{ uri: \"gst:videotestsrc ! videoconvert\" }"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("g.yaml:5:20: parameter 'uri' of node 'camera' (video_source) a gst: "
                       "pipeline must end in appsink"),
            std::string::npos)
      << r.out;
  r = run("validate " + graph("{ uri: \"/dev/video0\", fourcc: MJP }"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("parameter 'fourcc' of node 'camera' (video_source) must be 4 characters"),
            std::string::npos)
      << r.out;
  r = run("run " + graph("{ uri: \"/dev/video97\" }") + " --out " + out());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no camera '/dev/video97'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "frames.jsonl"));
}

}  // namespace
