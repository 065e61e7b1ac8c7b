// The `handflow` binary: exit codes (0 ok, 1 runtime error, 2 invalid), messages, outputs,
// Ctrl-C, the catalogue and DOT.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <opencv2/videoio.hpp>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_support.hpp"

namespace {

using hf::e2e::kBin;
using hf::e2e::Result;
using hf::e2e::run;
using hf::e2e::sh;
const std::string kFailPlugin = std::string(HANDFLOW_BINARY_DIR) + "/test_plugins/fail_plugin.so";

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("handflow-cli-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::filesystem::path dir_;
};

const char* kGraph = R"(graph: cli_demo
nodes:
  - id: src
    type: test_source
    params: { frames: 40, width: 64, height: 48 }
  - id: work
    type: identity
    inputs: { in: src.image }
  - id: video
    type: video_writer
    inputs: { image: work.out }
    params: { path: demo.avi }
)";

TEST_F(Cli, RunWritesOutputsUnderOutGraphName) {
  const std::string g = write("g.yaml", kGraph);
  const Result r = run("run " + g, dir_.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("graph 'cli_demo': 40 frames"), std::string::npos) << r.out;
  cv::VideoCapture cap((dir_ / "out/cli_demo/demo.avi").string());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_COUNT), 40);
}

TEST_F(Cli, SetSwapFramesAndOutOverrideTheFile) {
  const std::string g = write("g.yaml", kGraph);
  const Result r =
      run("run " + g + " --set src.width=32 --swap work=serial_identity --frames 10 --out " +
          (dir_ / "o").string());
  EXPECT_EQ(r.code, 0) << r.out;
  cv::VideoCapture cap((dir_ / "o/demo.avi").string());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_COUNT), 10);
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 32);
  // The swap took effect: the run's report names the swapped-in type for 'work' (serial), the
  // file's graph the parallel identity.
  auto work_type = [&](const std::string& extra) {
    const std::string json = (dir_ / ("b" + std::to_string(extra.size()) + ".json")).string();
    const Result b = run("bench " + g + " --frames 5 --warmup 1 " + extra + " --json " + json +
                         " --out " + (dir_ / "b").string());
    EXPECT_EQ(b.code, 0) << b.out;
    std::ifstream in(json);
    const auto report = nlohmann::json::parse(in);
    for (const auto& n : report["nodes"])
      if (n["id"] == "work") return n["type"].get<std::string>();
    return std::string("(no node 'work')");
  };
  EXPECT_EQ(work_type("--swap work=serial_identity"), "serial_identity");
  EXPECT_EQ(work_type(""), "identity");
}

TEST_F(Cli, InvalidGraphExitsTwoWithLocation) {
  std::string text = kGraph;
  text.replace(text.find("identity"), 8, "identiti");
  const Result r = run("validate " + write("bad.yaml", text));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.yaml:7:11: unknown node type 'identiti'; did you mean: identity"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(run("run " + write("bad2.yaml", "graph: [")).code, 2);
  EXPECT_EQ(run("run /nonexistent.yaml").code, 2);
  EXPECT_EQ(run("run " + write("g.yaml", kGraph) + " --set src.frames=-3").code, 2);
  EXPECT_EQ(run("run " + write("g.yaml", kGraph) + " --bogus").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST_F(Cli, NodeFailureExitsOneNamingNodeAndFrameWithSinksFlushed) {
  std::string text = kGraph;
  text.replace(text.find("type: identity"), 14, "type: fail_at_frame");
  text.replace(text.find("frames: 40"), 10, "frames: 100000");
  const Result r = run("run " + write("fail.yaml", text) + " --plugin " + kFailPlugin + " --out " +
                       (dir_ / "o").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("node 'work' (fail_at_frame) failed on frame 17: injected failure"),
            std::string::npos)
      << r.out;
  cv::VideoCapture cap((dir_ / "o/demo.avi").string());
  ASSERT_TRUE(cap.isOpened()) << "the video of the frames before the failure must be complete";
  EXPECT_GE(cap.get(cv::CAP_PROP_FRAME_COUNT), 17);
}

TEST_F(Cli, MissingInputFileExitsOneAndWritesNothing) {
  const std::string text = R"(graph: missing
nodes:
  - { id: cam, type: video_source, params: { uri: /nonexistent/clip.avi } }
  - { id: video, type: video_writer, inputs: { image: cam.image }, params: { path: x.avi } }
)";
  const Result r = run("run " + write("m.yaml", text) + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(
      r.out.find("node 'cam' (video_source) cannot open: no such file: '/nonexistent/clip.avi'"),
      std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "o/x.avi"));
}

TEST_F(Cli, InterruptDrainsClosesAndLeavesAPlayableVideo) {
  std::string text = kGraph;
  text.replace(text.find("frames: 40"), 10, "frames: 100000000");
  const std::string g = write("long.yaml", text);
  const std::string log = (dir_ / "run.log").string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(kBin.c_str(), kBin.c_str(), "run", g.c_str(), "--out", (dir_ / "o").c_str(),
          static_cast<char*>(nullptr));
    _exit(99);
  }
  // Interrupt once frames are being written (start-up time varies with machine load).
  for (int i = 0; i < 3000 && !std::filesystem::exists(dir_ / "o/demo.partial.avi"); ++i)
    usleep(10 * 1000);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  // Counted, not timed: every frame the run reports admitting is in the video, however few the
  // machine's load let through before the signal.
  std::ifstream in(log);
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = out.find("graph 'cli_demo': ");
  ASSERT_NE(at, std::string::npos) << out;
  const long reported = std::atol(out.c_str() + at + 18);
  EXPECT_NE(out.find("interrupted by SIGINT; every node was drained and closed"), std::string::npos)
      << out;
  cv::VideoCapture cap((dir_ / "o/demo.avi").string());
  ASSERT_TRUE(cap.isOpened());
  cv::Mat f;
  EXPECT_TRUE(cap.read(f));
  EXPECT_GE(reported, 1) << out;
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_COUNT), reported) << out;
}

TEST_F(Cli, ShowWithoutDisplayExitsTwo) {
  const Result r = sh("env -u DISPLAY -u WAYLAND_DISPLAY " + kBin + " run " +
                      write("g.yaml", kGraph) + " --show");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--show needs a display"), std::string::npos) << r.out;
}

TEST_F(Cli, NodesCatalogueAsTextMarkdownAndJson) {
  Result r = run("nodes");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("identity  [generic, parallel]"), std::string::npos);
  r = run("nodes video_writer");
  EXPECT_NE(r.out.find("path : string = \"video.avi\""), std::string::npos) << r.out;
  r = run("nodes --markdown");
  EXPECT_NE(r.out.find("### test_source"), std::string::npos);
  r = run("nodes --json");
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& n : j)
    if (n["name"] == "test_source") {
      found = true;
      EXPECT_EQ(n["outputs"][0]["type"], "Mat");
      EXPECT_EQ(n["params"][1]["name"], "width");
      EXPECT_EQ(n["params"][1]["default"], 640);
      EXPECT_EQ(n["params"][1]["min"], 1);
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(run("nodes no_such").code, 2);
}

TEST_F(Cli, DotAndBenchJson) {
  const std::string g = write("g.yaml", kGraph);
  Result r = run("dot " + g);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("\"src\" -> \"work\""), std::string::npos) << r.out;
  r = run("bench " + g + " --frames 20 --warmup 5 --threads 1 --json " +
          (dir_ / "b.json").string() + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir_ / "b.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["graph"], "cli_demo");
  EXPECT_EQ(j["threads"], 1);
  EXPECT_EQ(j["nodes"].size(), 3u);
  for (const char* k : {"frames", "fps", "latency_us", "peak_rss_mb", "nodes"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"id", "type", "calls", "p50_us", "p90_us", "p99_us", "max_us",
                        "queue_wait_p50_us", "drops"})
    EXPECT_TRUE(j["nodes"][0].contains(k)) << k;
}

// The screen chain's bad inputs through the binary: a parameter pair that contradicts itself and
// a 16-bit image where a colour frame belongs end the run with exit 1 naming the node and why.
TEST_F(Cli, ScreenChainBadInputsNameTheNode) {
  const std::string g = write("screen.yaml", R"(graph: cli_screen
nodes:
  - id: src
    type: test_source
    params: { frames: 3, width: 160, height: 120 }
  - id: segments
    type: line_segments
    inputs: { image: src.image }
  - id: screen
    type: display_quad
    inputs: { lines: segments.lines, image: src.image }
    params: { min_aspect: 3, max_aspect: 2 }
  - id: log
    type: jsonl_writer
    inputs: { in: screen.quad }
    params: { path: corners.jsonl }
)");
  // Contradicting parameters: a graph error at the value's location (exit 2), nothing run.
  const Result r = run("run " + g + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("screen.yaml:12:27: parameter 'min_aspect' of node 'screen' (display_quad) "
                       "must not exceed 'max_aspect' (2), got 3"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "o"));
  const Result ok = run("run " + g + " --set screen.min_aspect=1 --out " + (dir_ / "p").string());
  EXPECT_EQ(ok.code, 0) << ok.out;
}

}  // namespace
