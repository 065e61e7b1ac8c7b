// The command line's own behaviour, through the binary: --help for every command (generated from
// the definition that parses it), "did you mean" for commands, options, node ids and parameters,
// the log levels (--log-level, -v, -q, HANDFLOW_LOG), and the root cause of a stream that does not
// open.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tests/e2e/cli_support.hpp"

namespace {

using hf::e2e::Result;
using hf::e2e::run;
using hf::e2e::sh;

const std::string kPreview = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/synthetic_preview.yaml";

// The commands `handflow --help` lists under "Subcommands:".
std::vector<std::string> listed_commands() {
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0) << r.out;
  std::vector<std::string> names;
  std::istringstream in(r.out.substr(r.out.find("Subcommands:")));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line) && line.rfind("  ", 0) == 0) {
    std::istringstream words(line);
    std::string name;
    words >> name;
    names.push_back(name);
  }
  return names;
}

TEST(CliHelp, EveryCommandHasHelpThatListsWhatItParses) {
  const std::vector<std::string> cmds = listed_commands();
  const std::set<std::string> listed(cmds.begin(), cmds.end());
  for (const char* c :
       {"run", "validate", "dot", "nodes", "bench", "eval", "render-dataset", "synth-realism"})
    EXPECT_TRUE(listed.count(c)) << c << " is not in handflow --help";
  for (const auto& c : cmds) {
    const Result h = run(c + " --help");
    EXPECT_EQ(h.code, 0) << c << ": " << h.out;
    EXPECT_NE(h.out.find("Usage: handflow " + c), std::string::npos) << h.out;
    EXPECT_EQ(run("help " + c).out, h.out) << c;
    // Every option the help shows is one the command accepts: each is parsed, so none is
    // "unknown option" (a value-taking option fails on its missing value instead).
    std::smatch m;
    std::string text = h.out;
    const std::regex opt(R"(\n  (--[a-z][a-z-]*))");
    while (std::regex_search(text, m, opt)) {
      const std::string flag = m[1];
      text = m.suffix();
      if (flag == "--help") continue;
      const Result r = run(c + " " + flag);
      EXPECT_EQ(r.out.find("unknown option"), std::string::npos) << c << " " << flag << r.out;
    }
  }
  // The flags of run as they were documented before the move to CLI11 are all still there.
  const Result run_help = run("run --help");
  for (const char* f : {"--set", "--swap", "--plugin", "--frames", "--threads", "--out",
                        "--profile", "--show", "--allow-outside-out", "--strict"})
    EXPECT_NE(run_help.out.find(f), std::string::npos) << f;
  const Result bench_help = run("bench --help");
  for (const char* f : {"--warmup", "--json", "--strict", "--profile"})
    EXPECT_NE(bench_help.out.find(f), std::string::npos) << f;
}

TEST(CliHelp, NoArgumentsPrintsHelpAndExitsTwo) {
  const Result r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("Subcommands:"), std::string::npos) << r.out;
}

TEST(CliSuggest, MistypedCommandOptionNodeAndParameter) {
  Result r = run("runn " + kPreview);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown command 'runn'; did you mean: run?"), std::string::npos) << r.out;
  r = run("help vaildate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("did you mean: validate"), std::string::npos) << r.out;
  r = run("run " + kPreview + " --fames 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown option '--fames'; did you mean: --frames"), std::string::npos)
      << r.out;
  r = run("bench " + kPreview + " --warmpu=3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown option '--warmpu'; did you mean: --warmup"), std::string::npos)
      << r.out;
  r = run("validate " + kPreview + " --set camra.seed=2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no node 'camra' in graph 'synthetic_preview'; did you mean: camera?"),
            std::string::npos)
      << r.out;
  r = run("validate " + kPreview + " --set camera.sed=2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown parameter 'sed' for node 'camera' (synthetic_rgbd); did you "
                       "mean: seed"),
            std::string::npos)
      << r.out;
  // Bad values are named with the option.
  r = run("run " + kPreview + " --frames -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--frames: expects an integer >= 0, got '-1'"), std::string::npos) << r.out;
  r = run("run " + kPreview + " --out=");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("run");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("GRAPH is required"), std::string::npos) << r.out;
  r = run("run " + kPreview + " stray");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unexpected argument 'stray'"), std::string::npos) << r.out;
}

// A node type that only a plugin in the plugin folders (or the build's plugins/) provides: the
// message names the plugin and how to load it, for `nodes NAME`, a graph file and a near miss.
TEST(CliSuggest, ANodeOfAnUnloadedPluginNamesThePlugin) {
  const std::string plugins = std::string(HANDFLOW_BINARY_DIR) + "/plugins";
  const std::string env = "HANDFLOW_PLUGIN_PATH=/nonexistent ";
  Result r = sh(env + hf::e2e::kBin + " nodes example_invert");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.out.find("unknown node type 'example_invert' (plugin " + plugins +
                 "/example_plugin.so provides it: --plugin " + plugins + "/example_plugin.so"),
      std::string::npos)
      << r.out;
  r = sh(env + hf::e2e::kBin + " nodes example_invrt");
  EXPECT_NE(r.out.find("did you mean: example_invert (plugin " + plugins + "/example_plugin.so)"),
            std::string::npos)
      << r.out;
  const auto dir = hf::e2e::fresh_test_dir("handflow-plugin-hint");
  std::ofstream(dir / "g.yaml") << "graph: hint\nnodes:\n  - id: src\n    type: test_source\n"
                                   "  - id: inv\n    type: example_invert\n"
                                   "    inputs: { image: src.image }\n";
  r = run("validate " + (dir / "g.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("g.yaml:6:11: unknown node type 'example_invert' (plugin "),
            std::string::npos)
      << r.out;
  // Loaded, it is known.
  EXPECT_EQ(run("nodes example_invert --plugin " + plugins + "/example_plugin.so").code, 0);
  std::filesystem::remove_all(dir);
}

TEST(CliLog, LevelsFromFlagsAndEnvironment) {
  const auto dir = hf::e2e::fresh_test_dir("handflow-log");
  const std::string args = "run " + kPreview + " --frames 2 --out " + dir.string();
  // Default (warn): no info or debug lines.
  Result r = run(args);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("handflow: info:"), std::string::npos) << r.out;
  // -vv: debug, naming each node opened and the files written.
  r = run("-vv " + args);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("handflow: debug: node 'camera' (synthetic_rgbd) opened"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("handflow: info: graph 'synthetic_preview' loaded"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("handflow: info: wrote " + (dir / "truth.jsonl").string()),
            std::string::npos)
      << r.out;
  // The same after the command, and from the environment.
  EXPECT_NE(run(args + " --log-level debug").out.find("debug: node 'camera'"), std::string::npos);
  r = sh("HANDFLOW_LOG=info " + hf::e2e::kBin + " " + args);
  EXPECT_NE(r.out.find("handflow: info: wrote"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("handflow: debug:"), std::string::npos) << r.out;
  // The flag wins over the environment; -q leaves errors only (the run's summary line stays).
  r = sh("HANDFLOW_LOG=debug " + hf::e2e::kBin + " -q " + args);
  EXPECT_EQ(r.out.find("handflow: debug:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("handflow: info:"), std::string::npos) << r.out;
  // Unknown levels stop before anything runs, naming where the level came from.
  r = run(args + " --log-level loud");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--log-level: unknown log level 'loud'"), std::string::npos) << r.out;
  r = sh("HANDFLOW_LOG=loud " + hf::e2e::kBin + " " + args);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("HANDFLOW_LOG: unknown log level 'loud'"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

// A stream that does not open says why (the hostname, the refused port), not "unknown format".
TEST(CliLog, StreamOpenFailureNamesTheRootCause) {
  const auto dir = hf::e2e::fresh_test_dir("handflow-url");
  auto graph = [&](const std::string& uri) {
    const auto p = dir / "url.yaml";
    std::ofstream(p) << "graph: url_probe\nnodes:\n  - id: camera\n    type: video_source\n"
                        "    params: { uri: \""
                     << uri << "\" }\n  - id: log\n    type: jsonl_writer\n"
                     << "    inputs: { in: camera.image }\n";
    return "run " + p.string() + " --frames 1 --out " + (dir / "out").string();
  };
  Result r = run(graph("http://no-such-host.invalid/cam.mjpg"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("cannot resolve host 'no-such-host.invalid'"), std::string::npos) << r.out;
  r = run(graph("http://127.0.0.1:1/cam.mjpg"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("cannot connect to 127.0.0.1:1 (Connection refused)"), std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "log.jsonl"));
  std::filesystem::remove_all(dir);
}

}  // namespace
