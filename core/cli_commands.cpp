// The built-in commands (run, validate, dot, nodes, bench) and what every graph command shares:
// loading a graph with the command line's overrides, and running it with progress and stop
// signals.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <thread>

#include "core/bench_plot.hpp"
#include "core/catalogue.hpp"
#include "core/command.hpp"
#include "core/log.hpp"
#include "core/plugin.hpp"

namespace hf {

namespace {
std::atomic<Scheduler*> g_active{nullptr};
std::atomic<int> g_stop_signal{0};  // the first stop signal of the current run, 0 = none

// SIGINT (Ctrl-C), SIGTERM (kill, systemd, docker stop) and SIGHUP (the terminal closed) stop a
// run alike: the sources stop, the frames in flight drain, every node is closed (outputs renamed
// into place) and the exit code is 128 + the signal, the shell's convention (130, 143, 129).
// A second one exits at once with 128 + that signal. A SIGHUP that was ignored when handflow
// started (nohup) stays ignored.
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

void on_stop_signal(int sig) {
  int none = 0;
  if (!g_stop_signal.compare_exchange_strong(none, sig)) _exit(128 + sig);  // the second: leave
  if (Scheduler* s = g_active.load()) s->request_stop();
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
  }
  return "a signal";
}

// Installs on_stop_signal for the lifetime of a run, through the closing of its nodes, and puts
// the previous handlers back.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < std::size(kStopSignals); ++i) {
      sigaction(kStopSignals[i], nullptr, &old_[i]);
      if (kStopSignals[i] == SIGHUP && old_[i].sa_handler == SIG_IGN) continue;
      sigaction(kStopSignals[i], &sa, nullptr);
    }
  }
  ~StopSignals() {
    for (size_t i = 0; i < std::size(kStopSignals); ++i)
      sigaction(kStopSignals[i], &old_[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_[std::size(kStopSignals)]{};
};

int interrupted_exit_code(const RunReport& r) {
  return 128 + (r.stop_signal ? r.stop_signal : SIGINT);
}

// --show: a display sink on every image output of a render-stage node.
void add_displays(GraphConfig& g) {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if ((!d || !*d) && (!w || !*w))
    throw ConfigError("--show needs a display, but neither DISPLAY nor WAYLAND_DISPLAY is set");
  std::vector<NodeConfig> extra;
  for (const auto& n : g.nodes) {
    const NodeSpec* s = Registry::global().find(n.type);
    if (!s || s->stage != "render") continue;
    for (const auto& o : s->outputs) {
      if (o.type != "Mat") continue;
      NodeConfig c = added_node("show_" + n.id + "_" + o.name, "display", "image",
                                n.id + "." + o.name, "--show");
      c.params.push_back({"title", {n.id + "." + o.name, "--show"}});
      c.inputs[0].overflow = "drop_oldest";
      c.inputs[0].capacity = 1;
      extra.push_back(std::move(c));
    }
  }
  if (extra.empty()) throw ConfigError("--show: the graph has no render node with an image output");
  for (auto& c : extra) g.nodes.push_back(std::move(c));
}

// `handflow --version`: what a bug report needs (the commit, the plugin ABI a plugin must be
// built for, the libraries actually loaded).

int cmd_run(const GraphArgs& a) {
  const ValidGraph g = load_graph(a);
  RunOptions o;
  o.threads = a.threads;
  o.max_frames = a.frames;
  o.strict = a.strict;
  o.out_dir = a.out.empty() ? default_out_dir(g) : a.out;
  o.trace = !a.profile.empty();
  const RunReport r = run_graph(g, o, isatty(STDERR_FILENO), a.profile);
  std::fprintf(stderr,
               "handflow: graph '%s': %llu frames in %.2f s (%.1f fps, latency p50 %.0f us), "
               "outputs in %s\n",
               g.name.c_str(), static_cast<unsigned long long>(r.frames_total), r.seconds, r.fps,
               r.latency_p50_us, o.out_dir.string().c_str());
  for (const auto& s : r.sources)
    if (s.dropped)
      std::fprintf(stderr, "handflow: source '%s' dropped %llu frames (drop_oldest)\n",
                   s.id.c_str(), static_cast<unsigned long long>(s.dropped));
  print_corrupt_input_warnings(r);
  if (!r.error.empty()) {
    std::fprintf(stderr, "handflow: error: %s\n", r.error.c_str());
    return kExitRuntime;
  }
  if (r.interrupted) {
    std::fprintf(stderr, "handflow: interrupted by %s; every node was drained and closed\n",
                 signal_name(r.stop_signal ? r.stop_signal : SIGINT));
    return interrupted_exit_code(r);
  }
  return kExitOk;
}

int cmd_validate(const GraphArgs& a) {
  const ValidGraph g = load_graph(a);
  int sources = 0;
  for (const auto& n : g.nodes) sources += n.spec->is_source();
  std::printf("%s: graph '%s' is valid: %zu nodes (%d sources)\n", g.file.c_str(), g.name.c_str(),
              g.nodes.size(), sources);
  return kExitOk;
}

int cmd_dot(const GraphArgs& a) {
  std::cout << to_dot(load_graph(a));
  return kExitOk;
}

struct NodesArgs {
  std::string name, out;
  std::vector<std::string> plugins;
  bool markdown = false, json = false;
};

int cmd_nodes(const NodesArgs& a) {
  load_plugins_from_env();
  for (const auto& p : a.plugins) load_plugin(p);
  std::vector<const NodeSpec*> specs = Registry::global().all();
  if (!a.name.empty()) {
    if (!Registry::global().find(a.name))
      throw ConfigError("unknown node type '" + a.name + "'" + unknown_type_hint(a.name) +
                        " ('handflow nodes' lists all)");
    specs = {&Registry::global().get(a.name)};
  }
  const std::string text = a.json       ? catalogue_json(specs).dump(2) + "\n"
                           : a.markdown ? catalogue_markdown(specs)
                                        : catalogue_text(specs, !a.name.empty());
  if (a.out.empty())
    std::cout << text;
  else
    write_file_atomic(a.out, text);
  return kExitOk;
}

int cmd_bench(const GraphArgs& a) {
  const ValidGraph g = load_graph(a);
  RunOptions o;
  o.threads = a.threads;
  o.strict = a.strict;
  o.max_frames = a.frames >= 0 ? a.frames : 300;
  o.warmup = a.warmup >= 0 ? a.warmup : 30;
  o.out_dir = a.out.empty() ? default_out_dir(g) + "/bench" : a.out;
  o.trace = !a.profile.empty();
  const RunReport r = run_graph(g, o, isatty(STDERR_FILENO), a.profile);
  if (!r.error.empty()) {
    std::fprintf(stderr, "handflow: error: %s\n", r.error.c_str());
    return kExitRuntime;
  }
  std::cout << r.table();
  for (const auto& [path, text] :
       {std::pair{a.json, a.json.empty() ? "" : r.to_json().dump(2) + "\n"},
        std::pair{a.plot, a.plot.empty() ? "" : latency_svg(r)}}) {
    if (path.empty()) continue;
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    write_file_atomic(path, text);
    log().info("wrote {}", path);
  }
  return r.interrupted ? interrupted_exit_code(r) : kExitOk;
}

// A command on GraphArgs: its options are `flags`, its action `fn`.
CommandSetup graph_command(std::vector<std::string> flags, int (*fn)(const GraphArgs&),
                           std::string footer = "") {
  return [flags = std::move(flags), fn, footer = std::move(footer)](CLI::App& app) {
    auto a = std::make_shared<GraphArgs>();
    add_graph_options(app, *a, flags);
    if (!footer.empty()) app.footer(footer);
    return [a, fn] { return fn(*a); };
  };
}

HF_REGISTER_COMMAND("run", "run a graph; outputs go under --out (default out/<graph>/)",
                    graph_command({"--set", "--swap", "--plugin", "--frames", "--threads", "--out",
                                   "--profile", "--show", "--allow-outside-out", "--strict"},
                                  cmd_run,
                                  "A writer's path outside --out is refused unless "
                                  "--allow-outside-out. Corrupt input frames are counted and "
                                  "named (--strict: an error, exit 1). Ctrl-C, SIGTERM and SIGHUP "
                                  "drain the frames in flight and close every node."))

HF_REGISTER_COMMAND("validate", "check a graph file (and the overrides) without running it",
                    graph_command({"--set", "--swap", "--plugin", "--allow-outside-out"},
                                  cmd_validate))

HF_REGISTER_COMMAND("dot", "print the graph as Graphviz DOT (handflow dot G | dot -Tpng > g.png)",
                    graph_command({"--set", "--swap", "--plugin"}, cmd_dot))

HF_REGISTER_COMMAND(
    "bench", "run a graph and print per-node latency (p50/p90/p99/max), throughput and memory",
    graph_command({"--set", "--swap", "--plugin", "--frames", "--warmup", "--threads", "--out",
                   "--json", "--plot", "--profile", "--allow-outside-out", "--strict"},
                  cmd_bench,
                  "Defaults: 300 frames after 30 warm-up frames, outputs under "
                  "out/<graph>/bench/."))

HF_REGISTER_COMMAND("nodes", "the node catalogue: every node with its ports and parameters",
                    [](CLI::App& app) {
                      auto a = std::make_shared<NodesArgs>();
                      app.add_option("NAME", a->name, "one node type, in full");
                      app.add_flag("--markdown", a->markdown, "as Markdown (nodes/CATALOGUE.md)");
                      app.add_flag("--json", a->json, "as JSON");
                      app.add_option("--plugin", a->plugins, "load this plugin first (repeatable)")
                          ->allow_extra_args(false);
                      app.add_option("--out", a->out, "write to FILE instead of stdout");
                      return [a] { return cmd_nodes(*a); };
                    })

}  // namespace

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) throw RuntimeError("cannot write " + path);
  }
  std::filesystem::rename(tmp, path);
}

ValidGraph load_graph(const GraphArgs& a) {
  load_plugins_from_env();
  for (const auto& p : a.plugins) load_plugin(p);
  GraphConfig g = load_graph_file(a.graph);
  g.allow_outside_out = a.allow_outside_out;
  for (const auto& p : g.plugins) load_plugin(p);
  std::vector<std::string> notes;
  for (const auto& s : a.swaps) {
    apply_swap(g, s, &notes);
    log().debug("--swap {}", s);
  }
  for (const auto& s : a.sets) {
    apply_set(g, s);
    log().debug("--set {}", s);
  }
  if (a.show) add_displays(g);
  for (const auto& n : notes) std::fprintf(stderr, "handflow: note: %s\n", n.c_str());
  ValidGraph v = validate(g, Registry::global());
  log().info("graph '{}' loaded from {}: {} nodes", v.name, a.graph, v.nodes.size());
  return v;
}

void print_corrupt_input_warnings(const RunReport& r) {
  std::istringstream lines(r.corrupt_input_warnings());
  for (std::string line; std::getline(lines, line);)
    std::fprintf(stderr, "handflow: warning: %s\n", line.c_str());
}

std::string default_out_dir(const ValidGraph& g) {
  return "out/" + g.name;
}

RunReport run_graph(const ValidGraph& g, const RunOptions& opts, bool progress,
                    const std::string& trace_path) {
  Scheduler sched(g, opts);
  g_stop_signal = 0;
  g_active = &sched;
  const StopSignals stop_signals;
  std::mutex mu;
  std::condition_variable cv;
  bool finished = false;
  std::thread reporter;
  if (progress) {
    reporter = std::thread([&] {
      std::unique_lock lock(mu);
      while (!cv.wait_for(lock, std::chrono::milliseconds(500), [&] { return finished; })) {
        const Progress p = sched.progress();
        const double fps = p.seconds > 0 ? p.frames_done / p.seconds : 0;
        if (p.frames_expected > 0 && fps > 0)
          std::fprintf(stderr, "\r  %s: frame %lld/%lld  %.1f fps  ETA %.1f s   ", g.name.c_str(),
                       static_cast<long long>(p.frames_done),
                       static_cast<long long>(p.frames_expected), fps,
                       (p.frames_expected - p.frames_done) / fps);
        else
          std::fprintf(stderr, "\r  %s: frame %lld  %.1f fps   ", g.name.c_str(),
                       static_cast<long long>(p.frames_done), fps);
      }
      std::fprintf(stderr, "\n");
    });
  }
  // Stops the progress line however run() ends (it throws when a node cannot open). The stop
  // signals stay handled until every node is closed: a signal while outputs are being renamed
  // into place must not kill the process half way.
  struct Restore {
    std::mutex& mu;
    std::condition_variable& cv;
    bool& finished;
    std::thread& reporter;
    ~Restore() {
      {
        std::lock_guard lock(mu);
        finished = true;
      }
      cv.notify_all();
      if (reporter.joinable()) reporter.join();
      g_active = nullptr;
    }
  };
  RunReport r;
  {
    Restore restore{mu, cv, finished, reporter};
    try {
      r = sched.run();
    } catch (...) {
      sched.close();
      throw;
    }
  }
  const std::string close_errors = sched.close();
  if (!close_errors.empty()) r.error += (r.error.empty() ? "" : "\n") + close_errors;
  if (const int sig = g_stop_signal.load()) {
    r.stop_signal = sig;
    r.interrupted = r.error.empty();
  }
  for (const NodeReport& n : r.nodes)
    if (n.drops)
      log().info("node '{}' ({}) dropped {} packets (drop_oldest)", n.id, n.type, n.drops);
  log().debug("graph '{}': {} frames, {} threads, at most {} frames in flight", g.name,
              r.frames_total, r.threads, r.max_frames_in_flight);
  if (!trace_path.empty()) {
    sched.write_trace(trace_path);
    log().info("wrote {}", trace_path);
  }
  return r;
}

}  // namespace hf
