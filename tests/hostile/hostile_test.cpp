// Hostile inputs from the probe of issue 25, replayed through the `handflow` binary: a path that
// is a printf format, a truncated plugin, a graph "file" that is a device, a FIFO or huge,
// duplicate YAML keys, and SIGTERM/SIGHUP during a run. Each must end with a clear message and
// the documented exit code, never a crash or a hang; what was valid before still works.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/hostile/hostile_support.hpp"

namespace {

namespace fs = std::filesystem;
using hf::test::contains;
using hf::test::Hostile;
using hf::test::kBin;
using hf::test::Result;
using hf::test::sh;

const std::string kPreview = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/synthetic_preview.yaml";
const std::string kExamplePlugin = std::string(HANDFLOW_PLUGIN_DIR) + "/example_plugin.so";

// Line 9, column 21 is the value of `path`.
std::string frames_graph(const std::string& path) {
  return "graph: frames_demo\n"
         "nodes:\n"
         "  - id: src\n"
         "    type: test_source\n"
         "    params: { frames: 12, width: 32, height: 24 }\n"
         "  - id: frames\n"
         "    type: image_writer\n"
         "    inputs: { image: src.image }\n"
         "    params: { path: \"" +
         path + "\" }\n";
}

// Before: %s crashed in snprintf (SIGSEGV), the others wrote garbage names or read stray
// arguments, and `validate` called all of them valid.
TEST_F(Hostile, ImagePathIsNotAPrintfFormat) {
  for (const std::string bad : {"%s.png", "%n.png", "%f.png", "%*d.png", "%p.png", "%c.png",
                                "%-5d.png", "%d_%d.png", "%0d.png", "%99999d.png", "frame.png"}) {
    SCOPED_TRACE(bad);
    const Result v = run("validate " + kPreview + " --set depth.path=" + bad);
    EXPECT_EQ(v.code, 2) << v.out;
    EXPECT_TRUE(contains(
        v.out, "--set depth.path=" + bad + ": parameter 'path' of node 'depth' (image_writer)"))
        << v.out;
  }
  // In a graph file: its file:line:col; and `run` stops before anything runs.
  for (const std::string bad : {"%s.png", "%n.png"}) {
    SCOPED_TRACE(bad);
    const Result f = run("validate " + write("g.yaml", frames_graph(bad)));
    EXPECT_EQ(f.code, 2) << f.out;
    EXPECT_TRUE(contains(f.out, "g.yaml:9:21: parameter 'path' of node 'frames' (image_writer)"))
        << f.out;
    const Result r = run("run g.yaml --out o");
    EXPECT_FALSE(r.crashed()) << r.out;
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_FALSE(fs::exists(dir_ / "o")) << "nothing may run";
  }
  const Result s = run("validate g.yaml --set frames.path=%s.png");
  EXPECT_TRUE(contains(s.out, "not a frame-index conversion; only %d, %Nd and %0Nd")) << s.out;
  const Result none = run("validate g.yaml --set frames.path=frame.png");
  EXPECT_TRUE(contains(none.out, "every frame would overwrite the same file")) << none.out;

  // What was valid still writes the files it named.
  write("ok.yaml", frames_graph("d/%05d.png"));
  Result ok = run("run ok.yaml --out o");
  ASSERT_EQ(ok.code, 0) << ok.out;
  for (int f = 0; f < 12; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "o/d/%05d.png", f);
    EXPECT_TRUE(fs::exists(dir_ / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "o/d/00012.png"));
  ok = run("run ok.yaml --frames 3 --out p --set frames.path=a%%b_%d.png");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(dir_ / "p/a%b_2.png"));
  ok = run("run ok.yaml --frames 3 --out q --set frames.path=%3d.png");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(dir_ / "q/  2.png"));
  EXPECT_EQ(run("validate " + kPreview + " --set depth.path=x%d.png").code, 0);
}

// Before: dlopen of a cut-short library died of SIGBUS (exit 135).
TEST_F(Hostile, TruncatedPluginIsRefusedBeforeDlopen) {
  std::ifstream in(kExamplePlugin, std::ios::binary);
  const std::string lib((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(lib.size(), 30000u);
  const std::string g = write("g.yaml", frames_graph("%06d.png"));
  for (size_t size : {size_t{0}, size_t{10}, size_t{64}, size_t{1000}, size_t{30000},
                      lib.size() / 2, lib.size() - 1}) {
    SCOPED_TRACE(size);
    std::ofstream(dir_ / "t.so", std::ios::binary | std::ios::trunc).write(lib.data(), size);
    const Result r = run("validate g.yaml --plugin t.so");
    EXPECT_FALSE(r.crashed()) << r.out;
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_TRUE(contains(r.out, "plugin 't.so': truncated or not an ELF shared object (")) << r.out;
  }
  const Result text = run("validate g.yaml --plugin g.yaml");
  EXPECT_EQ(text.code, 2) << text.out;
  EXPECT_TRUE(contains(text.out,
                       "plugin 'g.yaml': truncated or not an ELF shared object (no ELF "
                       "magic number)"))
      << text.out;
  const Result cut = run("validate g.yaml --plugin t.so");
  EXPECT_TRUE(contains(cut.out, "bytes, but its section header table ends at byte")) << cut.out;
  // The whole library still loads.
  const Result whole = run("validate g.yaml --plugin " + kExamplePlugin);
  EXPECT_EQ(whole.code, 0) << whole.out;
}

// Before: /dev/zero was read until memory ran out and a FIFO blocked for ever.
TEST_F(Hostile, GraphFileMustBeARegularFileUnderTheLimit) {
  ASSERT_EQ(mkfifo((dir_ / "fifo.yaml").c_str(), 0600), 0);
  fs::create_directories(dir_ / "folder.yaml");
  {
    std::ofstream big(dir_ / "big.yaml");
    big << frames_graph("%06d.png");
    const std::string comment = "# " + std::string(1000, 'x') + "\n";
    for (int i = 0; i < 5 * 1024; ++i) big << comment;  // ~5 MiB of comments: valid YAML
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/zero", "/dev/zero: cannot read graph file: it is a character device"},
      {"fifo.yaml", "fifo.yaml: cannot read graph file: it is a FIFO"},
      {"folder.yaml", "folder.yaml: cannot read graph file: it is a directory"},
      {"big.yaml", "more than the limit of 4194304 bytes"},
      {"missing.yaml", "missing.yaml: cannot read graph file: No such file or directory"}};
  // Every command that loads a graph on /dev/zero; the other files with validate and run.
  for (const auto& [file, message] : cases)
    for (const std::string command : {"validate", "run", "dot", "bench", "eval"}) {
      if (file != "/dev/zero" && command != "validate" && command != "run") continue;
      SCOPED_TRACE(command + " " + file);
      const Result r = run(command + " " + file);
      EXPECT_EQ(r.code, 2) << r.out;
      EXPECT_TRUE(contains(r.out, message)) << r.out;
    }
  // A graph file reached through a symlink is still a regular file.
  write("g.yaml", frames_graph("%06d.png"));
  fs::create_symlink(dir_ / "g.yaml", dir_ / "link.yaml");
  EXPECT_EQ(run("validate link.yaml").code, 0);
}

// Found by graph_fuzz (2026-12-22): a list as a key (`? - id: events`) reached a reader that took
// every key as a string; yaml-cpp's bad conversion escaped as exit 1 without a location (and
// aborted the harness). Any key that is not a plain name is now a graph error at the key.
TEST_F(Hostile, AKeyThatIsNotANameIsAValidationError) {
  const std::string base = "graph: keys\nnodes:\n  - id: src\n    type: test_source\n";
  const char* cases[][2] = {
      {"list_key.yaml", "? - id: events\n: 1\n"},             // a list as a top-level key
      {"map_key.yaml", "    params: { ? { a: 1 } : 2 }\n"},   // a map as a parameter name
      {"empty_key.yaml", "    inputs: { ? : src.image }\n"},  // an empty key
  };
  for (const auto& [name, extra] : cases) {
    write(name, base + extra);
    for (const std::string cmd : {"validate ", "run "}) {
      const Result r = run(cmd + name + (cmd == "run " ? " --out o" : ""));
      EXPECT_EQ(r.code, 2) << name << "\n" << r.out;
      EXPECT_TRUE(contains(r.out, std::string(name) + ":")) << r.out;
      EXPECT_TRUE(contains(r.out, "a key must be a plain name, not a list, a map or empty"))
          << name << "\n"
          << r.out;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "o")) << "nothing may run";
}

// Before: the last of two equal keys won silently (frames: 7), and a second `nodes:` was ignored.
TEST_F(Hostile, DuplicateKeysAreValidationErrors) {
  const std::string base =
      "graph: dup\n"
      "nodes:\n"
      "  - id: src\n"
      "    type: test_source\n";
  write("params.yaml", base + "    params: { frames: 5, frames: 7 }\n");
  Result r = run("validate params.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out,
                       "params.yaml:5:26: duplicate key 'frames' (first at line 5, column "
                       "15)"))
      << r.out;
  r = run("run params.yaml --out o");
  EXPECT_EQ(r.code, 2) << r.out;

  write("nodes.yaml", base + "nodes:\n  - { id: other, type: test_source }\n");
  r = run("validate nodes.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "nodes.yaml:5:1: duplicate key 'nodes' (first at line 2, column 1)"))
      << r.out;

  write("block.yaml", base + "    type: identity\n");
  r = run("validate block.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "block.yaml:5:5: duplicate key 'type'")) << r.out;

  // Equal keys in different maps, and an alias used twice, are fine.
  write("ok.yaml", base +
                       "    params: &p { frames: 5, width: 8, height: 8 }\n"
                       "  - id: src2\n    type: test_source\n    params: *p\n"
                       "  - id: sink\n    type: null_sink\n    inputs: { in: src.image }\n");
  r = run("validate ok.yaml");
  EXPECT_EQ(r.code, 0) << r.out;
}

// Runs `handflow run` on a long graph, sends `sig` once the outputs are being written, and checks
// the run drained and closed: exit 128 + sig, every output under its name, the video playable.
void expect_stop_signal_closes_outputs(const fs::path& dir, int sig) {
  const fs::path g = dir / "long.yaml";
  std::ofstream(g) << R"(graph: long
nodes:
  - id: src
    type: test_source
    params: { frames: 100000000, width: 64, height: 48 }
  - id: video
    type: video_writer
    inputs: { image: src.image }
    params: { path: demo.avi }
  - id: log
    type: jsonl_writer
    inputs: { in: src.image }
    params: { path: log.jsonl }
)";
  const fs::path out = dir / ("o" + std::to_string(sig));
  const pid_t pid = fork();
  if (pid == 0) {
    // A SIGHUP ignored by whoever started the tests (nohup) would stay ignored in handflow.
    for (int s : {SIGINT, SIGTERM, SIGHUP}) signal(s, SIG_DFL);
    execl(kBin.c_str(), kBin.c_str(), "run", g.c_str(), "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(99);
  }
  for (int i = 0;
       i < 3000 && !(fs::exists(out / "demo.partial.avi") && fs::exists(out / "log.partial.jsonl"));
       ++i)
    usleep(10 * 1000);
  usleep(300 * 1000);
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(contains(e.path().filename().string(), ".partial")) << e.path();
  cv::VideoCapture cap((out / "demo.avi").string());
  ASSERT_TRUE(cap.isOpened());
  cv::Mat f;
  EXPECT_TRUE(cap.read(f));
  EXPECT_GT(cap.get(cv::CAP_PROP_FRAME_COUNT), 0);
  std::ifstream log(out / "log.jsonl");
  std::string line, last;
  int lines = 0;
  while (std::getline(log, line)) {
    last = line;
    ++lines;
  }
  EXPECT_GT(lines, 0);
  EXPECT_NO_THROW(nlohmann::json::parse(last)) << "the last line must be complete";
}

// Before: SIGTERM and SIGHUP killed the run outright: demo.partial.avi (no index) and
// log.partial.jsonl were left behind.
TEST_F(Hostile, TermAndHupDrainCloseAndRenameOutputs) {
  expect_stop_signal_closes_outputs(dir_, SIGTERM);
  expect_stop_signal_closes_outputs(dir_, SIGHUP);
}

// Before: `validate` called a graph of only sources valid and `run` refused it; an id with a
// quote broke `handflow dot`'s output; "expects int" did not say which node.
TEST_F(Hostile, ValidateAgreesWithRunAndNamesTheNode) {
  const std::string src =
      "graph: g\nnodes:\n  - id: src\n    type: test_source\n    params: { frames: 2";
  write("only.yaml", src + " }\n");
  for (const std::string cmd : {"validate", "run", "dot"}) {
    const Result r = run(cmd + " only.yaml");
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
    EXPECT_TRUE(contains(r.out, "has only sources")) << r.out;
  }
  write("typed.yaml", src +
                          ", width: nope }\n  - id: log\n    type: jsonl_writer\n"
                          "    inputs: { in: src.image }\n");
  const Result typed = run("validate typed.yaml");
  EXPECT_EQ(typed.code, 2);
  EXPECT_TRUE(contains(typed.out,
                       "typed.yaml:5:33: parameter 'width' of node 'src' (test_source) "
                       "expects int"))
      << typed.out;
  write("quoted.yaml", "graph: g\nnodes:\n  - id: \"a\\\"b\"\n    type: test_source\n");
  const Result quoted = run("dot quoted.yaml");
  EXPECT_EQ(quoted.code, 2) << quoted.out;
  EXPECT_TRUE(contains(quoted.out, "quoted.yaml:3:9: node id")) << quoted.out;
}

// Before: a FIFO as video_source's uri blocked in open() and ignored the first SIGINT.
TEST_F(Hostile, AFifoOrFolderIsNoVideo) {
  ASSERT_EQ(mkfifo((dir_ / "pipe").c_str(), 0600), 0);
  fs::create_directories(dir_ / "folder");
  for (const std::string what : {"pipe", "folder"}) {
    write("g.yaml",
          "graph: fifo\nnodes:\n  - id: cam\n    type: video_source\n    params: { uri: " +
              (dir_ / what).string() +
              " }\n  - id: log\n    type: jsonl_writer\n    inputs: { in: cam.image }\n");
    const Result r = run("run g.yaml --out out");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_TRUE(contains(r.out, "cam")) << r.out;
    EXPECT_TRUE(contains(r.out, "not a video file")) << r.out;
  }
}

// Before: a live source paced at 0.02 fps held SIGINT until its next frame (still running 23 s
// later); a second SIGINT exited and left a 0-byte log.partial.jsonl. Now the wait ends with the
// stop: the run exits long before the next frame (20 s away) with its outputs renamed.
TEST_F(Hostile, LiveSourceStopsWithoutWaitingForItsNextFrame) {
  const fs::path g = dir_ / "slow.yaml";
  std::ofstream(g) << R"(graph: slow_camera
nodes:
  - id: src
    type: test_source
    params: { frames: 10, width: 64, height: 48, fps: 0.05, live: true }
  - id: log
    type: jsonl_writer
    inputs: { in: src.image }
    params: { path: log.jsonl }
)";
  const fs::path out = dir_ / "out";
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGINT, SIG_DFL);
    execl(kBin.c_str(), kBin.c_str(), "run", g.c_str(), "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(99);
  }
  for (int i = 0; i < 3000 && !fs::exists(out / "log.partial.jsonl"); ++i) usleep(10 * 1000);
  usleep(300 * 1000);  // frame 0 is through; frame 1 is due in ~20 s
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  int status = 0;
  // Waits at most 10 s (then kills): a run still waiting for frame 1 fails here, not by hanging.
  pid_t done = 0;
  for (int i = 0; i < 1000 && (done = waitpid(pid, &status, WNOHANG)) == 0; ++i) usleep(10 * 1000);
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL() << "still running 10 s after SIGINT: the stop waited for the next frame";
  }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(waited, 10.0);  // an ordering: before frame 1 (20 s), not a speed target
  EXPECT_TRUE(fs::exists(out / "log.jsonl"));
  EXPECT_FALSE(fs::exists(out / "log.partial.jsonl"));
}

}  // namespace
