// The `handflow` command line. Built-in commands: run, validate, nodes, dot, bench. Other parts
// of the project add commands (eval, render-dataset, ...) with HF_REGISTER_COMMAND.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/graph_config.hpp"
#include "core/scheduler.hpp"

namespace hf {

using CommandFn = std::function<int(const std::vector<std::string>& args)>;

struct Command {
  std::string name, usage, summary;
  CommandFn run;
};
void register_command(Command c);

// The options every graph command shares, parsed from argv.
struct GraphArgs {
  std::string graph;
  std::vector<std::string> sets, swaps, plugins;
  int64_t frames = -1, warmup = -1;
  int threads = -1;
  std::string out, profile, json;
  bool show = false;
  bool allow_outside_out = false;  // writers may write outside --out (GraphConfig)
  bool strict = false;             // corrupt inputs are errors (RunOptions::strict)
};

// Parses `args` (after the command name); `allowed` lists the flags this command takes.
// Throws ConfigError on an unknown flag or a missing/invalid value.
GraphArgs parse_graph_args(const std::vector<std::string>& args,
                           const std::vector<std::string>& allowed);

// Loads plugins (HANDFLOW_PLUGIN_PATH, --plugin, the graph's `plugins:`), the graph file, applies
// --set/--swap (and --show), and validates. Notes (e.g. dropped params) are printed to stderr.
ValidGraph load_graph(const GraphArgs& a);

// Runs a validated graph with progress on stderr (when it is a terminal) and Ctrl-C handling.
// Returns the report; throws RuntimeError if a node cannot open.
RunReport run_graph(const ValidGraph& g, const RunOptions& opts, bool progress,
                    const std::string& trace_path = "");

// Prints RunReport::corrupt_input_warnings() on stderr, "handflow: warning: " before each line.
void print_corrupt_input_warnings(const RunReport& r);

// The default output folder of a graph: out/<graph name>/.
std::string default_out_dir(const ValidGraph& g);

int cli_main(int argc, char** argv);

namespace detail {
struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { register_command(std::move(c)); }
};
}  // namespace detail

}  // namespace hf

#define HF_REGISTER_COMMAND(NAME, USAGE, SUMMARY, FN)                \
  static const ::hf::detail::CommandRegistrar HF_CONCAT(hf_command_, \
                                                        __LINE__){{NAME, USAGE, SUMMARY, FN}};
