// The engine's log: one spdlog logger named "handflow" on stderr, lines "handflow: LEVEL: text".
// Levels: trace, debug, info, warn, error, off. The level is HANDFLOW_LOG's when that is set,
// otherwise warn; `handflow --log-level L`, `-v` (info), `-vv` (debug), `-q` (error) set it for a
// run. What logs at which level:
//   info   graph loaded, plugin loaded, output files written, packets dropped by drop_oldest edges
//   debug  every node opened and closed, --set/--swap applied, every image file written, the
//          run's threads and frames in flight
// Nothing is configured at library load; the first log() call creates the logger.
#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace hf {

spdlog::logger& log();

// Sets the engine's level and OpenCV's own (cv::utils::logging) to match: trace = VERBOSE,
// debug = DEBUG, info and warn = WARNING (OpenCV's INFO lines are its start-up chatter), error =
// ERROR, off = SILENT. Throws ConfigError on another name, saying
// where it came from (`origin`, e.g. "--log-level" or "HANDFLOW_LOG").
void set_log_level(const std::string& level, const std::string& origin);

// The level names, for help texts and validators.
const char* log_level_names();

}  // namespace hf
