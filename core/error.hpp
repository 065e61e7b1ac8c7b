// Error types and the CLI's exit codes: 0 ok, 1 runtime error, 2 invalid graph or arguments.
#pragma once

#include <stdexcept>
#include <string>

namespace hf {

enum ExitCode : int { kExitOk = 0, kExitRuntime = 1, kExitInvalid = 2 };

// A problem with a graph file, a parameter, or the command line: found before any frame runs.
// `what()` is the full message, starting with the location ("file:line:col: ") when known.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& msg) : std::runtime_error(msg) {}
  ConfigError(const std::string& location, const std::string& msg)
      : std::runtime_error(location.empty() ? msg : location + ": " + msg) {}
};

// A failure while a graph runs (bad input data, a missing file, a node's own error).
class RuntimeError : public std::runtime_error {
 public:
  explicit RuntimeError(const std::string& msg) : std::runtime_error(msg) {}
};

}  // namespace hf
