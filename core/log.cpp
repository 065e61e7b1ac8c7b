#include "core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <opencv2/core/utils/logger.hpp>

#include "core/error.hpp"

namespace hf {
namespace {

struct Level {
  const char* name;
  spdlog::level::level_enum ours;
  cv::utils::logging::LogLevel opencv;
};
constexpr Level kLevels[] = {
    {"trace", spdlog::level::trace, cv::utils::logging::LOG_LEVEL_VERBOSE},
    {"debug", spdlog::level::debug, cv::utils::logging::LOG_LEVEL_DEBUG},
    {"info", spdlog::level::info, cv::utils::logging::LOG_LEVEL_WARNING},
    {"warn", spdlog::level::warn, cv::utils::logging::LOG_LEVEL_WARNING},
    {"error", spdlog::level::err, cv::utils::logging::LOG_LEVEL_ERROR},
    {"off", spdlog::level::off, cv::utils::logging::LOG_LEVEL_SILENT},
};

const Level* find_level(const std::string& name) {
  for (const auto& l : kLevels)
    if (name == l.name) return &l;
  return nullptr;
}

std::shared_ptr<spdlog::logger> make_logger() {
  auto l = spdlog::stderr_color_mt("handflow");
  l->set_pattern("handflow: %^%l%$: %v");
  l->set_level(spdlog::level::warn);
  // An unknown HANDFLOW_LOG is not fatal here (a library must not throw at its first log line);
  // the CLI checks it and stops with an error.
  if (const char* env = std::getenv("HANDFLOW_LOG"))
    if (const Level* lv = find_level(env)) l->set_level(lv->ours);
  return l;
}

}  // namespace

spdlog::logger& log() {
  static const std::shared_ptr<spdlog::logger> logger = make_logger();
  return *logger;
}

void set_log_level(const std::string& level, const std::string& origin) {
  const Level* lv = find_level(level);
  if (!lv)
    throw ConfigError(origin + ": unknown log level '" + level + "'; the levels are " +
                      log_level_names());
  log().set_level(lv->ours);
  cv::utils::logging::setLogLevel(lv->opencv);
}

const char* log_level_names() {
  return "trace, debug, info, warn, error, off";
}

}  // namespace hf
