// Outputs from the probe of issue 25, replayed through the `handflow` binary: nothing is written
// outside --out, nothing is written through a link planted in it, two writers never share a
// file, and an output that could not be written completely (a full disk; here the file-size
// limit, which fails writes the same way) is never renamed into place: the run fails naming the
// .partial file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/e2e/cli_support.hpp"
#include "tests/hostile/hostile_support.hpp"

namespace {

namespace fs = std::filesystem;
using hf::e2e::read_text;
using hf::test::contains;
using hf::test::Hostile;
using hf::test::Result;

// Synthetic first-person frames; their truth as JSON lines. The `path` value is at line 9, col 21.
std::string truth_graph(const std::string& path, int frames = 6,
                        const std::string& second_writer = "") {
  return "graph: truth_demo\n"
         "nodes:\n"
         "  - id: camera\n"
         "    type: synthetic_egocentric\n"
         "    params: { frames: " +
         std::to_string(frames) +
         " }\n"
         "  - id: log\n"
         "    type: jsonl_writer\n"
         "    inputs: { in: camera.truth }\n"
         "    params: { path: \"" +
         path + "\" }\n" + second_writer;
}

TEST_F(Hostile, ALinkPlantedAtThePartialFileIsNotFollowed) {
  // Before: log.partial.jsonl was opened through the link and the victim overwritten.
  write("victim.txt", "keep me\n");
  write("g.yaml", truth_graph("log.jsonl"));
  fs::create_directories(dir_ / "out");
  fs::create_symlink(dir_ / "victim.txt", dir_ / "out" / "log.partial.jsonl");
  const Result r = run("run g.yaml --out out");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_text(dir_ / "victim.txt"), "keep me\n");
  EXPECT_FALSE(fs::is_symlink(dir_ / "out" / "log.jsonl"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "log.partial.jsonl"));
  EXPECT_NE(read_text(dir_ / "out" / "log.jsonl").find("\"frame\":5"), std::string::npos);
  // A link at the final name is replaced by the finished file, not written through.
  fs::remove(dir_ / "out" / "log.jsonl");
  fs::create_symlink(dir_ / "victim.txt", dir_ / "out" / "log.jsonl");
  ASSERT_EQ(run("run g.yaml --out out").code, 0);
  EXPECT_EQ(read_text(dir_ / "victim.txt"), "keep me\n");
  EXPECT_FALSE(fs::is_symlink(dir_ / "out" / "log.jsonl"));
}

TEST_F(Hostile, OutputPathsOutsideOutAreValidationErrors) {
  // Before: ../ and absolute writer paths wrote wherever they pointed.
  write("g.yaml", truth_graph("log.jsonl"));
  const std::string absolute = (dir_ / "abs.jsonl").string();
  for (const std::string& bad :
       {std::string("../escape.jsonl"), std::string("a/../../escape.jsonl"), absolute}) {
    const Result r = run("run g.yaml --out out --set log.path=" + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_TRUE(contains(r.out, "--set log.path=" + bad)) << r.out;
    EXPECT_TRUE(contains(r.out, "outside the output folder")) << r.out;
    EXPECT_EQ(run("validate g.yaml --set log.path=" + bad).code, 2) << bad;
  }
  EXPECT_FALSE(fs::exists(dir_ / "escape.jsonl"));
  EXPECT_FALSE(fs::exists(dir_ / "abs.jsonl"));
  // In the graph file itself: the location is the value's.
  write("bad.yaml", truth_graph("../escape.jsonl"));
  const Result r = run("validate bad.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.out, "bad.yaml:9:21")) << r.out;
  // Inside --out a sub-folder is fine, and the documented flag allows the rest.
  EXPECT_EQ(run("run g.yaml --out out --set log.path=sub/../in.jsonl").code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "in.jsonl"));
  const Result allowed = run("run g.yaml --out out --allow-outside-out --set log.path=" + absolute);
  EXPECT_EQ(allowed.code, 0) << allowed.out;
  EXPECT_TRUE(fs::exists(dir_ / "abs.jsonl"));
}

TEST_F(Hostile, TwoWritersOnOnePathAreAValidationError) {
  // Before: accepted; the file ended with NUL bytes and interleaved lines.
  const std::string second =
      "  - id: log2\n"
      "    type: jsonl_writer\n"
      "    inputs: { in: camera.truth }\n"
      "    params: { path: \"./log.jsonl\" }\n";
  write("g.yaml", truth_graph("log.jsonl", 6, second));
  const Result r = run("run g.yaml --out out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "g.yaml:13:21")) << r.out;  // the second writer's path
  EXPECT_TRUE(contains(r.out, "g.yaml:9:21")) << r.out;   // and where the first one is
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Hostile, AnOutputThatCannotBeWrittenStaysPartialAndFailsTheRun) {
  // Before (a full disk): exit 0, a JSONL with a cut last line and a broken AVI renamed into
  // place. A 16 KiB file-size limit fails the writes as a full disk does (EFBIG for ENOSPC).
  write("g.yaml", truth_graph("log.jsonl", 60));
  auto limited = [&](int kib, const std::string& args) {
    return hf::test::sh("cd " + dir_.string() + " && ulimit -f " + std::to_string(kib) + " && " +
                        hf::test::kBin + " " + args);
  };
  const Result r = limited(16, "run g.yaml --out out");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "cannot write")) << r.out;
  EXPECT_TRUE(contains(r.out, "log.partial.jsonl")) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "log.jsonl")) << "an incomplete file renamed into place";
  EXPECT_TRUE(fs::exists(dir_ / "out" / "log.partial.jsonl"));
  // A video cut short the same way.
  write("v.yaml",
        "graph: video_demo\nnodes:\n  - id: src\n    type: test_source\n"
        "    params: { frames: 60, pattern: noise }\n  - id: video\n    type: video_writer\n"
        "    inputs: { image: src.image }\n    params: { path: clip.avi }\n");
  const Result v = limited(256, "run v.yaml --out out");
  EXPECT_EQ(v.code, 1) << v.out;
  EXPECT_TRUE(contains(v.out, "clip.partial.avi")) << v.out;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "clip.avi"));
  // Without the limit both complete.
  EXPECT_EQ(run("run g.yaml --out out").code, 0);
  EXPECT_EQ(run("run v.yaml --out out").code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "log.jsonl"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "clip.avi"));
}

TEST_F(Hostile, EmptyOutAndPathLikeGraphNamesAreRefused) {
  // Before: --out '' silently used the default folder, and a graph named ../../../x wrote its
  // default output folder out/../../../x outside the working folder.
  write("g.yaml", truth_graph("log.jsonl"));
  const Result empty = run("run g.yaml --out \"\"");
  EXPECT_EQ(empty.code, 2) << empty.out;
  EXPECT_TRUE(contains(empty.out, "--out: needs a folder")) << empty.out;
  std::string named = truth_graph("log.jsonl");
  named.replace(named.find("truth_demo"), 10, "../../../x");
  write("named.yaml", named);
  const Result r = run("run named.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "named.yaml:1:8")) << r.out;
  EXPECT_TRUE(contains(r.out, "graph name")) << r.out;
}

}  // namespace
