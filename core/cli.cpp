#include "core/cli.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include <oneapi/tbb/version.h>
#include <spdlog/version.h>

#include <opencv2/core/utility.hpp>

#include "core/catalogue.hpp"
#include "core/plugin.hpp"

namespace hf {
extern const char* const kGitCommit;       // build_info.cpp, generated (cmake/build_info.cmake)
extern const char* const kXnnpackVersion;  // the same

namespace {

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> c;
  return c;
}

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

const std::vector<std::string> kValueFlags = {"--set",    "--swap",    "--plugin",
                                              "--frames", "--warmup",  "--threads",
                                              "--out",    "--profile", "--json"};

int64_t to_int(const std::string& flag, const std::string& v, int64_t lo) {
  try {
    size_t used = 0;
    const long long x = std::stoll(v, &used);
    if (used == v.size() && x >= lo) return x;
  } catch (const std::exception&) {
  }
  throw ConfigError(flag + " expects an integer >= " + std::to_string(lo) + ", got '" + v + "'");
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp);
    if (!out) throw RuntimeError("cannot write " + path);
    out << text;
  }
  std::filesystem::rename(tmp, path);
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
void print_version() {
  std::cout << "handflow " << HANDFLOW_VERSION << "\n"
            << "commit: " << kGitCommit << "\n"
            << "plugin ABI: " << kPluginAbiVersion << "\n"
            << "OpenCV: " << cv::getVersionString() << "\n"
            << "oneTBB: " << TBB_runtime_version() << " (built with " << TBB_VERSION_STRING << ")\n"
            << "spdlog: " << SPDLOG_VER_MAJOR << "." << SPDLOG_VER_MINOR << "." << SPDLOG_VER_PATCH
            << "\n"
            << "XNNPACK (mediapipe_hands plugin): " << kXnnpackVersion << "\n"
            << "compiler: " << __VERSION__ << "\n";
}

void print_help() {
  std::cout << "handflow " << HANDFLOW_VERSION
            << " - dataflow engine for real-time hand tracking\n\nusage: handflow COMMAND "
               "[ARGS]\n\ncommands:\n";
  for (const auto& [name, c] : commands())
    std::cout << "  " << c.usage << "\n      " << c.summary << "\n";
  std::cout
      << "\ncommon options: --set id.param=value  --swap id=type  --plugin PATH\n"
         "environment: HANDFLOW_PLUGIN_PATH (plugin folders), HANDFLOW_DATA (real data folder)\n"
         "exit codes: 0 ok, 1 runtime error, 2 invalid graph or arguments, 128 + signal when\n"
         "stopped by SIGINT (130), SIGTERM (143) or SIGHUP (129)\n";
}

int cmd_run(const std::vector<std::string>& args) {
  const GraphArgs a =
      parse_graph_args(args, {"--set", "--swap", "--plugin", "--frames", "--threads", "--out",
                              "--profile", "--show", "--allow-outside-out", "--strict"});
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

int cmd_validate(const std::vector<std::string>& args) {
  const ValidGraph g =
      load_graph(parse_graph_args(args, {"--set", "--swap", "--plugin", "--allow-outside-out"}));
  int sources = 0;
  for (const auto& n : g.nodes) sources += n.spec->is_source();
  std::printf("%s: graph '%s' is valid: %zu nodes (%d sources)\n", g.file.c_str(), g.name.c_str(),
              g.nodes.size(), sources);
  return kExitOk;
}

int cmd_dot(const std::vector<std::string>& args) {
  std::cout << to_dot(load_graph(parse_graph_args(args, {"--set", "--swap", "--plugin"})));
  return kExitOk;
}

int cmd_nodes(const std::vector<std::string>& args) {
  bool markdown = false, json = false;
  std::string name, out;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--markdown")
      markdown = true;
    else if (args[i] == "--json")
      json = true;
    else if (args[i] == "--plugin" && i + 1 < args.size())
      load_plugin(args[++i]);
    else if (args[i] == "--out" && i + 1 < args.size())
      out = args[++i];
    else if (args[i].rfind("--", 0) == 0)
      throw ConfigError("nodes: unknown option '" + args[i] + "'");
    else
      name = args[i];
  }
  load_plugins_from_env();
  std::vector<const NodeSpec*> specs = Registry::global().all();
  if (!name.empty()) specs = {&Registry::global().get(name)};
  const std::string text = json       ? catalogue_json(specs).dump(2) + "\n"
                           : markdown ? catalogue_markdown(specs)
                                      : catalogue_text(specs, !name.empty());
  if (out.empty())
    std::cout << text;
  else
    write_file_atomic(out, text);
  return kExitOk;
}

int cmd_bench(const std::vector<std::string>& args) {
  GraphArgs a =
      parse_graph_args(args, {"--set", "--swap", "--plugin", "--frames", "--warmup", "--threads",
                              "--out", "--json", "--profile", "--allow-outside-out", "--strict"});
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
  if (!a.json.empty()) {
    const auto parent = std::filesystem::path(a.json).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    write_file_atomic(a.json, r.to_json().dump(2) + "\n");
  }
  return r.interrupted ? interrupted_exit_code(r) : kExitOk;
}

const bool kBuiltins = [] {
  register_command(
      {"run",
       "run GRAPH [--set id.param=v]... [--swap id=type]... [--frames N] [--threads N] "
       "[--out DIR] [--profile trace.json] [--show] [--allow-outside-out] [--strict]",
       "run a graph; outputs go under DIR (default out/<graph>/); a writer's path outside DIR "
       "is refused unless --allow-outside-out; corrupt input frames are counted and named "
       "(--strict: an error, exit 1)",
       cmd_run});
  register_command({"validate", "validate GRAPH [--set ...] [--swap ...] [--allow-outside-out]",
                    "check a graph file without running it", cmd_validate});
  register_command({"nodes", "nodes [NAME] [--markdown | --json] [--out FILE]",
                    "the node catalogue: every node with its ports and parameters", cmd_nodes});
  register_command({"dot", "dot GRAPH", "print the graph as Graphviz DOT", cmd_dot});
  register_command(
      {"bench",
       "bench GRAPH [--frames N] [--warmup N] [--threads N] [--json FILE] [--out DIR] "
       "[--allow-outside-out] [--strict]",
       "run a graph and print per-node latency (p50/p90/p99/max), throughput and memory",
       cmd_bench});
  return true;
}();

}  // namespace

void register_command(Command c) {
  const std::string name = c.name;
  commands()[name] = std::move(c);
}

GraphArgs parse_graph_args(const std::vector<std::string>& args,
                           const std::vector<std::string>& allowed) {
  GraphArgs a;
  auto allowed_flag = [&](const std::string& f) {
    return std::find(allowed.begin(), allowed.end(), f) != allowed.end();
  };
  for (size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i], value;
    if (flag.rfind("--", 0) != 0) {
      if (!a.graph.empty())
        throw ConfigError("unexpected argument '" + flag + "' (the graph is '" + a.graph + "')");
      a.graph = flag;
      continue;
    }
    if (const auto eq = flag.find('='); eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag.resize(eq);
    } else if (std::find(kValueFlags.begin(), kValueFlags.end(), flag) != kValueFlags.end()) {
      if (i + 1 >= args.size()) throw ConfigError(flag + " needs a value");
      value = args[++i];
    }
    if (!allowed_flag(flag)) {
      std::string list;
      for (const auto& f : allowed) list += " " + f;
      throw ConfigError("unknown option '" + flag + "'; this command takes:" + list);
    }
    if (flag == "--set")
      a.sets.push_back(value);
    else if (flag == "--swap")
      a.swaps.push_back(value);
    else if (flag == "--plugin")
      a.plugins.push_back(value);
    else if (flag == "--frames")
      a.frames = to_int(flag, value, 0);
    else if (flag == "--warmup")
      a.warmup = to_int(flag, value, 0);
    else if (flag == "--threads")
      a.threads = static_cast<int>(to_int(flag, value, 0));
    else if (flag == "--out") {
      if (value.empty()) throw ConfigError("--out needs a folder (got an empty value)");
      a.out = value;
    } else if (flag == "--profile")
      a.profile = value;
    else if (flag == "--json")
      a.json = value;
    else if (flag == "--show")
      a.show = true;
    else if (flag == "--allow-outside-out")
      a.allow_outside_out = true;
    else if (flag == "--strict")
      a.strict = true;
  }
  if (a.graph.empty()) throw ConfigError("no graph file given");
  return a;
}

ValidGraph load_graph(const GraphArgs& a) {
  load_plugins_from_env();
  for (const auto& p : a.plugins) load_plugin(p);
  GraphConfig g = load_graph_file(a.graph);
  g.allow_outside_out = a.allow_outside_out;
  for (const auto& p : g.plugins) load_plugin(p);
  std::vector<std::string> notes;
  for (const auto& s : a.swaps) apply_swap(g, s, &notes);
  for (const auto& s : a.sets) apply_set(g, s);
  if (a.show) add_displays(g);
  for (const auto& n : notes) std::fprintf(stderr, "handflow: note: %s\n", n.c_str());
  return validate(g, Registry::global());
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
  if (!trace_path.empty()) sched.write_trace(trace_path);
  return r;
}

int cli_main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_help();
    return args.empty() ? kExitInvalid : kExitOk;
  }
  if (args[0] == "--version") {
    print_version();
    return kExitOk;
  }
  auto it = commands().find(args[0]);
  if (it == commands().end()) {
    std::fprintf(stderr, "handflow: unknown command '%s'; run 'handflow --help'\n",
                 args[0].c_str());
    return kExitInvalid;
  }
  try {
    return it->second.run(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "handflow: error: %s\n", e.what());
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "handflow: error: %s\n", e.what());
    return kExitRuntime;
  }
}

}  // namespace hf
