// Shared helpers of the MediaPipe runtime tests: where the model files and the real test data
// live, and the TI1K label file.
//
// Models come from scripts/fetch_mediapipe_models.sh (HANDFLOW_MODEL_DIR, default
// ~/.cache/handflow/mediapipe); a missing model is a test failure, never a skip. The data folder
// is HANDFLOW_DATA (default ../shared/data next to the project); missing data skips locally and
// fails when CI=true.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace handflow::mp::testing {

inline std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::string(value) : fallback;
}

inline std::filesystem::path model_dir() {
  const std::string home = env_or("HOME", ".");
  return env_or("HANDFLOW_MODEL_DIR", home + "/.cache/handflow/mediapipe");
}

// Path of a model file; records a failure with the fix when it is missing (returns "" then).
inline std::string model_path(const std::string& name) {
  const auto path = model_dir() / name;
  if (!std::filesystem::is_regular_file(path)) {
    ADD_FAILURE() << "model file " << path << " is missing: run "
                  << HANDFLOW_SOURCE_DIR "/scripts/fetch_mediapipe_models.sh "
                  << "(set HANDFLOW_MODEL_DIR to use another folder)";
    return "";
  }
  return path.string();
}

#define HANDFLOW_REQUIRE_MODEL(var, name)                            \
  const std::string var = ::handflow::mp::testing::model_path(name); \
  if (var.empty()) return

inline bool in_ci() {
  return env_or("CI", "") == "true";
}

inline std::filesystem::path data_dir() {
  return env_or("HANDFLOW_DATA", HANDFLOW_SOURCE_DIR "/../shared/data");
}

// Skips (locally) or fails (CI=true) when a data folder is absent.
#define HANDFLOW_REQUIRE_DATA(dir)                                                        \
  if (!std::filesystem::is_directory(dir)) {                                              \
    if (::handflow::mp::testing::in_ci()) FAIL() << "test data missing in CI: " << (dir); \
    GTEST_SKIP() << "test data not found: " << (dir) << " (set HANDFLOW_DATA)";           \
  }

// One line of TI1K's labels.txt; coordinates normalised to 0..1.
struct Ti1kLabel {
  std::string name;
  float x0, y0, x1, y1;  // hand bounding box
  float thumb_x, thumb_y, index_x, index_y;
};

inline std::vector<Ti1kLabel> read_ti1k_labels(const std::filesystem::path& file) {
  std::vector<Ti1kLabel> labels;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    Ti1kLabel l;
    if (fields >> l.name >> l.x0 >> l.y0 >> l.x1 >> l.y1 >> l.thumb_x >> l.thumb_y >> l.index_x >>
        l.index_y) {
      labels.push_back(l);
    }
  }
  return labels;
}

}  // namespace handflow::mp::testing
