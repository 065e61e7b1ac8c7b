// `handflow`'s command line on CLI11: the global options (--version, --log-level, -v, -q), the
// commands' own definitions (core/command.hpp), help from those definitions, "did you mean" for
// a mistyped command or option, and the exit codes.
#include "core/cli.hpp"

#include <oneapi/tbb/version.h>
#include <spdlog/version.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <opencv2/core/utility.hpp>
#include <stdexcept>

#include "core/command.hpp"
#include "core/log.hpp"
#include "core/plugin.hpp"
#include "core/suggest.hpp"

namespace hf {
extern const char* const kGitCommit;       // build_info.cpp, generated (cmake/build_info.cmake)
extern const char* const kXnnpackVersion;  // the same

namespace {

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> c;
  return c;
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

const char* const kFooter =
    "Run 'handflow COMMAND --help' (or 'handflow help COMMAND') for a command's options.\n"
    "Environment: HANDFLOW_PLUGIN_PATH (plugin folders), HANDFLOW_DATA (real data folder),\n"
    "HANDFLOW_LOG (log level, as --log-level).\n"
    "Exit codes: 0 ok, 1 runtime error, 2 invalid graph or arguments, 128 + signal when stopped\n"
    "by SIGINT (130), SIGTERM (143) or SIGHUP (129).";

const CLI::Validator kFolder(
    [](std::string& s) -> std::string {
      return s.empty() ? "needs a folder (got an empty value)" : "";
    },
    "");

// The name of every option of `app` and its parents, as typed ("--frames", "-v").
std::vector<std::string> option_names(const CLI::App* app) {
  std::vector<std::string> names;
  for (; app; app = app->get_parent())
    for (const CLI::Option* o : app->get_options()) {
      for (const auto& l : o->get_lnames()) names.push_back("--" + l);
      for (const auto& s : o->get_snames()) names.push_back("-" + s);
    }
  return names;
}

// The first argument that is not a global option (or its value): the command's name.
const std::string* command_word(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--log-level") {
      ++i;
      continue;
    }
    if (args[i].rfind("-", 0) != 0) return &args[i];
  }
  return nullptr;
}

std::vector<std::string> command_names() {
  std::vector<std::string> names;
  for (const auto& [name, _] : commands()) names.push_back(name);
  return names;
}

// The help of `app`, "Usage: handflow CMD ..." rather than CLI11's "Usage: CMD ...".
std::string help_text(const CLI::App& app) {
  std::string h = app.help();
  if (app.get_parent())
    if (const auto at = h.find("Usage: "); at != std::string::npos) h.insert(at + 7, "handflow ");
  return h;
}

// A parse error as the user should read it; `sub` is the command being parsed (or null).
std::string explain(const CLI::ParseError& e, const CLI::App& app, const CLI::App* sub) {
  const std::string who = sub ? "handflow " + sub->get_name() : "handflow";
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const std::vector<std::string> extra = app.remaining(true);
    for (const auto& x : extra)
      if (x.size() > 1 && x[0] == '-') {
        const std::string flag = x.substr(0, x.find('='));
        return who + ": unknown option '" + flag + "'" +
               did_you_mean(flag, option_names(sub ? sub : &app)) + " (" + who +
               " --help lists them)";
      }
    if (!extra.empty())
      return who + ": unexpected argument '" + extra.front() + "' (" + who + " --help)";
  }
  return who + ": " + e.what() + " (" + who + " --help)";
}

// Runs a command's action: a ConfigError is a bad graph or argument (exit 2), any other
// exception a runtime error (exit 1).
int run_action(const std::function<int()>& action) {
  try {
    return action();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "handflow: error: %s\n", e.what());
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "handflow: error: %s\n", e.what());
    return kExitRuntime;
  }
}

}  // namespace

void register_command(Command c) {
  const std::string name = c.name;
  commands()[name] = std::move(c);
}

void add_graph_options(CLI::App& app, GraphArgs& a, const std::vector<std::string>& flags) {
  app.add_option("GRAPH", a.graph, "the graph file (YAML)")->required();
  for (const auto& f : flags) {
    if (f == "--set")
      app.add_option("--set", a.sets, "override a parameter: node_id.param=value (repeatable)")
          ->type_name("ID.PARAM=VALUE")
          ->allow_extra_args(false);
    else if (f == "--swap")
      app.add_option("--swap", a.swaps, "replace a node's type: node_id=type (repeatable)")
          ->type_name("ID=TYPE")
          ->allow_extra_args(false);
    else if (f == "--plugin")
      app.add_option("--plugin", a.plugins, "load a plugin (.so) first (repeatable)")
          ->type_name("PATH")
          ->allow_extra_args(false);
    else if (f == "--frames")
      app.add_option("--frames", a.frames, "stop after N frames of each source")
          ->check(non_negative_integer());
    else if (f == "--warmup")
      app.add_option("--warmup", a.warmup, "frames run before measuring")
          ->check(non_negative_integer());
    else if (f == "--threads")
      app.add_option("--threads", a.threads, "worker threads (0 or unset: one per core)")
          ->check(non_negative_integer());
    else if (f == "--out")
      app.add_option("--out", a.out, "output folder (default out/<graph>/)")
          ->type_name("DIR")
          ->check(kFolder);
    else if (f == "--profile")
      app.add_option("--profile", a.profile, "write a Chrome trace (chrome://tracing, Perfetto)")
          ->type_name("TRACE.json");
    else if (f == "--plot")
      app.add_option("--plot", a.plot, "draw each node's latency histogram (SVG)")
          ->type_name("FILE.svg");
    else if (f == "--json")
      app.add_option("--json", a.json, "also write the results as JSON")->type_name("FILE");
    else if (f == "--show")
      app.add_flag("--show", a.show, "show every render node's image output in a window");
    else if (f == "--allow-outside-out")
      app.add_flag("--allow-outside-out", a.allow_outside_out,
                   "let writers write outside the output folder");
    else if (f == "--strict")
      app.add_flag("--strict", a.strict, "a corrupt input frame is an error (exit 1)");
    else
      throw std::logic_error("add_graph_options: unknown option " + f);
  }
}

int cli_main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  CLI::App app{"handflow " HANDFLOW_VERSION " - a dataflow engine for real-time hand tracking",
               "handflow"};
  app.fallthrough();  // the global options are accepted after the command too
  app.footer(kFooter);
  bool version = false;
  std::string level;
  int verbose = 0, quiet = 0;
  app.add_flag("--version", version, "the version, commit, plugin ABI and library versions");
  app.add_option("--log-level", level, std::string("log level: ") + log_level_names())
      ->type_name("LEVEL");
  app.add_flag("-v,--verbose", verbose, "more log output: -v info, -vv debug");
  app.add_flag("-q,--quiet", quiet, "errors only");

  std::map<const CLI::App*, CommandAction> actions;
  for (const auto& [name, c] : commands()) {
    CLI::App* sub = app.add_subcommand(name, c.summary);
    actions[sub] = c.setup(*sub);
  }
  if (args.empty()) {
    std::cout << help_text(app);
    return kExitInvalid;
  }
  if (const std::string* word = command_word(args);
      word && *word != "help" && !commands().count(*word)) {
    std::fprintf(stderr, "handflow: unknown command '%s'%s (handflow --help lists them)\n",
                 word->c_str(), did_you_mean(*word, command_names()).c_str());
    return kExitInvalid;
  }
  if (args[0] == "help") {
    if (args.size() == 1) {
      std::cout << help_text(app);
      return kExitOk;
    }
    if (!commands().count(args[1])) {
      std::fprintf(stderr, "handflow help: unknown command '%s'%s\n", args[1].c_str(),
                   did_you_mean(args[1], command_names()).c_str());
      return kExitInvalid;
    }
    std::cout << help_text(*app.get_subcommand(args[1]));
    return kExitOk;
  }
  const CLI::App* sub = nullptr;
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    for (const CLI::App* s : app.get_subcommands()) sub = s;
    std::cout << help_text(sub ? *sub : app);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    for (const CLI::App* s : app.get_subcommands()) sub = s;
    std::fprintf(stderr, "%s\n", explain(e, app, sub).c_str());
    return kExitInvalid;
  }
  if (version) {
    print_version();
    return kExitOk;
  }
  for (const CLI::App* s : app.get_subcommands()) sub = s;
  if (!sub) {
    std::fprintf(stderr, "handflow: no command given (handflow --help lists them)\n");
    return kExitInvalid;
  }
  const CommandAction& action = actions.at(sub);
  return run_action([&] {
    if (const char* env = std::getenv("HANDFLOW_LOG"); env && level.empty() && !verbose && !quiet)
      set_log_level(env, "HANDFLOW_LOG");
    else if (!level.empty())
      set_log_level(level, "--log-level");
    else
      set_log_level(quiet ? "error" : verbose >= 2 ? "debug" : verbose ? "info" : "warn", "-v/-q");
    return action();
  });
}

const CLI::Validator& non_negative_integer() {
  static const CLI::Validator v(
      [](std::string& s) -> std::string {
        size_t used = 0;
        try {
          if (std::stoll(s, &used) >= 0 && used == s.size()) return "";
        } catch (const std::exception&) {
        }
        return "expects an integer >= 0, got '" + s + "'";
      },
      "N");
  return v;
}

int run_with_args(const std::string& name, const CommandSetup& setup,
                  const std::vector<std::string>& args) {
  CLI::App root{"handflow", "handflow"};
  CLI::App* app = root.add_subcommand(name, "");
  const CommandAction action = setup(*app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  reversed.push_back(name);
  try {
    root.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << help_text(*app);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s\n", explain(e, root, app).c_str());
    return kExitInvalid;
  }
  return run_action(action);
}

}  // namespace hf
