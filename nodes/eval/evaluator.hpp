// `handflow eval GRAPH [--json FILE] [--quick] [--set ...] [--swap ...]`: accuracy against ground
// truth. Each documented system registers an Evaluator under its graph name (the `graph:` key of
// its file); the evaluator runs the graph, usually many times over synthetic sequences or real
// data, and returns named metrics. The command prints them as a table beside their targets and
// writes {"graph": ..., "metrics": {"<name>": value, ...}} with --json.
//
// Evaluators collect what a graph produces with run_collect(): it adds a collecting sink on each
// port asked for and returns every frame's packets, in frame order.
#pragma once

#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "core/cli.hpp"
#include "core/graph_config.hpp"

namespace hf::eval {

struct Metric {
  double value = 0;
  std::string target;  // e.g. "<= 3" or ">= 0.95" ("" = reported only)
  std::string note;    // e.g. "thesis: 0.70"
};
using Metrics = std::map<std::string, Metric>;

struct EvalOptions {
  GraphArgs graph;              // the graph file plus the user's --set/--swap/--plugin/--threads
  bool quick = false;           // fewer repetitions/frames (tests); the full protocol otherwise
  std::ostream* log = nullptr;  // progress lines (stderr by default)
};

struct Evaluator {
  std::string graph_name;
  std::string summary;
  std::function<Metrics(const EvalOptions&)> run;
};

void register_evaluator(Evaluator e);
const Evaluator* find_evaluator(const std::string& graph_name);

// The median (the mean of the two middle values for an even count); NaN when empty.
double median(std::vector<double> v);

// True when `value` meets `target` ("<= x", ">= x", "== x"); true for an empty target.
bool meets(double value, const std::string& target);

// Frames of packets, one map per frame: "node.port" -> packet.
using Collected = std::vector<std::map<std::string, Packet>>;

// Loads the graph of `opts` with extra `sets` (e.g. "camera.sequence=occlusion_1") and runs
// it to the end, collecting `ports` ("node.port"). Throws RuntimeError when a node fails.
Collected run_collect(const EvalOptions& opts, const std::vector<std::string>& sets,
                      const std::vector<std::string>& ports, int64_t max_frames = -1);

namespace detail {
struct EvaluatorRegistrar {
  explicit EvaluatorRegistrar(Evaluator e) { register_evaluator(std::move(e)); }
};
}  // namespace detail

}  // namespace hf::eval

#define HF_REGISTER_EVALUATOR(GRAPH_NAME, SUMMARY, FN)           \
  static const ::hf::eval::detail::EvaluatorRegistrar HF_CONCAT( \
      hf_evaluator_, __LINE__){{GRAPH_NAME, SUMMARY, FN}};
