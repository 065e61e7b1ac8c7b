// Defining a `handflow` command. A command declares its positionals and options on its own CLI11
// subcommand; that one definition parses the arguments, prints `handflow CMD --help` and feeds
// "did you mean" for a mistyped option. Built-in commands: core/cli_commands.cpp; others (eval,
// render-dataset, ...) register with HF_REGISTER_COMMAND next to their code.
//
//   HF_REGISTER_COMMAND("frobnicate", "what it does, in one line", [](CLI::App& app) {
//     auto a = std::make_shared<GraphArgs>();
//     add_graph_options(app, *a, {"--set", "--frames"});
//     auto quick = std::make_shared<bool>(false);
//     app.add_flag("--quick", *quick, "a shorter run");
//     return [a, quick] { return frobnicate(*a, *quick); };  // runs after a successful parse
//   })
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/cli.hpp"

namespace hf {

// Runs the command once its arguments are parsed; returns the exit code.
using CommandAction = std::function<int()>;
// Declares the command's positionals and options on `app` and returns its action, which reads
// the values the options are bound to (keep them in shared_ptrs the action captures).
using CommandSetup = std::function<CommandAction(CLI::App& app)>;

struct Command {
  std::string name, summary;
  CommandSetup setup;
};
void register_command(Command c);

// The GRAPH positional and the graph options in `flags`, bound to `a`. Known flags: --set,
// --swap, --plugin, --frames, --warmup, --threads, --out, --profile, --json, --plot, --show,
// --allow-outside-out, --strict. An unknown name is a programming error (std::logic_error).
void add_graph_options(CLI::App& app, GraphArgs& a, const std::vector<std::string>& flags);

// A check for an integer option: a whole number >= 0 ("--frames: expects an integer >= 0, got
// '-1'").
const CLI::Validator& non_negative_integer();

// Parses `args` with `setup`'s definition and runs the action, as `handflow NAME ARGS...` would:
// --help prints the help (exit 0), a bad argument is explained on stderr (exit 2), a ConfigError
// from the action exits 2 and another exception 1. For tests and for commands run from code.
int run_with_args(const std::string& name, const CommandSetup& setup,
                  const std::vector<std::string>& args);

namespace detail {
struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { register_command(std::move(c)); }
};
}  // namespace detail

}  // namespace hf

#define HF_REGISTER_COMMAND(NAME, SUMMARY, SETUP)                    \
  static const ::hf::detail::CommandRegistrar HF_CONCAT(hf_command_, \
                                                        __LINE__){{NAME, SUMMARY, SETUP}};
