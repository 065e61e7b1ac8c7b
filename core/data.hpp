// Where the real data lives: $HANDFLOW_DATA, else ../shared/data from the working directory
// (the project root). Evaluations and tests read every file listed there, never a copy.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace hf {

inline std::filesystem::path data_dir() {
  const char* env = std::getenv("HANDFLOW_DATA");
  return (env && *env) ? std::filesystem::path(env) : std::filesystem::path("../shared/data");
}

// True when running in CI (CI=true), where missing data is a failure rather than a skip.
inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

}  // namespace hf
