// The `handflow` command line: what the graph commands share (loading, running). Commands are
// defined with core/command.hpp; the built-in ones (run, validate, nodes, dot, bench) are in
// core/cli_commands.cpp, others (eval, render-dataset, ...) next to their code.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/graph_config.hpp"
#include "core/scheduler.hpp"

namespace hf {

// The options the graph commands share (add_graph_options, core/command.hpp, declares them).
struct GraphArgs {
  std::string graph;
  std::vector<std::string> sets, swaps, plugins;
  int64_t frames = -1, warmup = -1;
  int threads = -1;
  std::string out, profile, json, plot;
  bool show = false;
  bool allow_outside_out = false;  // writers may write outside --out (GraphConfig)
  bool strict = false;             // corrupt inputs are errors (RunOptions::strict)
};

// Loads plugins (HANDFLOW_PLUGIN_PATH, --plugin, the graph's `plugins:`), the graph file, applies
// --set/--swap (and --show), and validates. Notes (e.g. dropped params) are printed to stderr.
ValidGraph load_graph(const GraphArgs& a);

// Runs a validated graph with progress on stderr (when it is a terminal) and Ctrl-C handling.
// Returns the report; throws RuntimeError if a node cannot open.
RunReport run_graph(const ValidGraph& g, const RunOptions& opts, bool progress,
                    const std::string& trace_path = "");

// Prints RunReport::corrupt_input_warnings() on stderr, "handflow: warning: " before each line.
void print_corrupt_input_warnings(const RunReport& r);

// Writes `text` to `path` whole or not at all (a .partial file renamed into place); throws
// RuntimeError when it cannot be written.
void write_file_atomic(const std::string& path, const std::string& text);

// The default output folder of a graph: out/<graph name>/.
std::string default_out_dir(const ValidGraph& g);

int cli_main(int argc, char** argv);

}  // namespace hf
