#include "nodes/eval/evaluator.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "core/command.hpp"
#include "core/plugin.hpp"
#include "core/registry.hpp"
#include "core/scheduler.hpp"

namespace hf::eval {
namespace {

std::map<std::string, Evaluator>& evaluators() {
  static std::map<std::string, Evaluator> e;
  return e;
}

// Where eval_collect sinks put their packets, by key; one key per collecting sink.
struct Store {
  std::mutex mu;
  std::map<std::string, std::map<int64_t, Packet>> by_key;
};
Store& store() {
  static Store s;
  return s;
}

// eval_collect: a sink that keeps every packet for run_collect().
struct CollectParams {
  std::string key;
};
class Collect final : public Node {
 public:
  using Params = CollectParams;
  static NodeSpec spec() {
    return SpecBuilder<Collect>("eval_collect", "eval")
        .summary("Keeps every packet it receives for an evaluation (added by `handflow eval`).")
        .input<AnyType>("in", "any packet")
        .param(&Params::key, "key", "where the packets are kept")
        .parallel()
        .build();
  }
  explicit Collect(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override {
    std::lock_guard lock(store().mu);
    store().by_key[p_.key][ctx.frame()] = ctx.input(0);
  }

 private:
  Params p_;
};
HF_REGISTER_NODE(Collect)

int cmd_eval(EvalOptions opts) {
  opts.log = &std::cerr;
  const GraphConfig g = load_graph_file(opts.graph.graph);
  const Evaluator* e = find_evaluator(g.evaluation);
  if (!e) {
    std::string known;
    for (const auto& [name, _] : evaluators()) known += " " + name;
    throw ConfigError(g.file,
                      "no evaluation '" + g.evaluation + "' for graph '" + g.name +
                          "' (set 'evaluation: NAME' in the graph file); evaluations:" + known);
  }
  const Metrics m = e->run(opts);
  std::printf("%-44s %12s  %-10s %s\n", "metric", "value", "target", "");
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [name, v] : m) {
    std::printf("%-44s %12.4f  %-10s %s%s\n", name.c_str(), v.value, v.target.c_str(),
                v.target.empty() ? "" : (meets(v.value, v.target) ? "ok" : "MISSED"),
                v.note.empty() ? "" : ("  (" + v.note + ")").c_str());
    metrics[name] = v.value;
  }
  if (!opts.graph.json.empty()) {
    const std::string tmp = opts.graph.json + ".partial";
    {
      std::ofstream out(tmp);
      if (!out) throw RuntimeError("cannot write " + opts.graph.json);
      out << nlohmann::json{{"graph", g.name}, {"metrics", metrics}}.dump(2) << "\n";
    }
    std::filesystem::rename(tmp, opts.graph.json);
  }
  return kExitOk;
}

HF_REGISTER_COMMAND(
    "eval", "evaluate a documented system's graph against ground truth (synthetic and real data)",
    [](CLI::App& app) {
      auto opts = std::make_shared<EvalOptions>();
      add_graph_options(app, opts->graph,
                        {"--set", "--swap", "--plugin", "--threads", "--json", "--strict"});
      app.add_flag("--quick", opts->quick, "fewer repetitions and frames (the tests' protocol)");
      app.footer(
          "Prints one row per metric with its target and 'ok' or 'MISSED'; --json FILE writes "
          "{graph, metrics}. The graph's 'evaluation:' key names its evaluator.");
      return [opts] { return cmd_eval(*opts); };
    })

}  // namespace

void register_evaluator(Evaluator e) {
  const std::string name = e.graph_name;
  evaluators()[name] = std::move(e);
}

const Evaluator* find_evaluator(const std::string& graph_name) {
  auto it = evaluators().find(graph_name);
  return it == evaluators().end() ? nullptr : &it->second;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool meets(double value, const std::string& target) {
  if (target.size() < 3) return true;
  const double x = std::stod(target.substr(2));
  if (target.rfind("<=", 0) == 0) return value <= x;
  if (target.rfind(">=", 0) == 0) return value >= x;
  if (target.rfind("==", 0) == 0) return value == x;
  return true;
}

Collected run_collect(const EvalOptions& opts, const std::vector<std::string>& sets,
                      const std::vector<std::string>& ports, int64_t max_frames) {
  static std::atomic<int> run_id{0};
  load_plugins_from_env();
  for (const auto& p : opts.graph.plugins) load_plugin(p);
  GraphConfig g = load_graph_file(opts.graph.graph);
  for (const auto& p : g.plugins) load_plugin(p);
  for (const auto& s : opts.graph.swaps) apply_swap(g, s, nullptr);
  for (const auto& s : opts.graph.sets) apply_set(g, s);
  for (const auto& s : sets) apply_set(g, s);
  const std::string prefix = "run" + std::to_string(run_id++) + ":";
  for (const auto& port : ports) {
    NodeConfig c = added_node("eval_collect_" + std::to_string(&port - ports.data()),
                              "eval_collect", "in", port, "eval");
    c.params.push_back({"key", {prefix + port, "eval"}});
    g.nodes.push_back(std::move(c));
  }
  const ValidGraph vg = validate(g, Registry::global());
  RunOptions ro;
  ro.threads = opts.graph.threads;
  ro.max_frames = max_frames;
  ro.strict = opts.graph.strict;
  ro.out_dir =
      std::filesystem::temp_directory_path() / ("handflow-eval-" + std::to_string(getpid()));
  Scheduler s(vg, ro);
  const RunReport r = s.run();
  const std::string close_errors = s.close();
  if (opts.log) {
    std::istringstream lines(r.corrupt_input_warnings());
    for (std::string line; std::getline(lines, line);) *opts.log << "warning: " << line << '\n';
  }
  if (!r.error.empty()) throw RuntimeError(r.error);
  if (!close_errors.empty()) throw RuntimeError(close_errors);
  Collected out(r.frames_total);
  std::lock_guard lock(store().mu);
  for (const auto& port : ports) {
    auto& frames = store().by_key[prefix + port];
    for (auto& [f, p] : frames)
      if (f >= 0 && static_cast<size_t>(f) < out.size()) out[f][port] = std::move(p);
    store().by_key.erase(prefix + port);
  }
  return out;
}

}  // namespace hf::eval
