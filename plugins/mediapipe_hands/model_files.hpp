// Where the MediaPipe model files live and how they are checked before use: every file is read
// once, its SHA-256 compared with the digest compiled in from
// plugins/mediapipe_hands/models.sha256, and only then parsed from those same bytes (no window
// between check and use). A missing, unknown or altered file throws std::runtime_error naming the
// file and the fix (scripts/fetch_mediapipe_models.sh).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "plugins/mediapipe_hands/xnn_model.hpp"

namespace handflow::mp {

struct ModelDigest {
  const char* file;    // e.g. "hand_landmark_lite.tflite"
  const char* sha256;  // lower-case hex
};

// The digests of models.sha256, compiled in.
std::span<const ModelDigest> known_model_digests();
// The expected digest of a model file name; "" when the name is not listed.
std::string expected_digest(const std::string& file_name);

// HANDFLOW_MODEL_DIR, else $HOME/.cache/handflow/mediapipe; `dir` wins when non-empty.
std::filesystem::path model_dir(const std::string& dir = "");

// Reads `path` and checks it against the digest listed for `name` (default: the path's file
// name). Returns the verified bytes; throws std::runtime_error otherwise.
std::vector<uint8_t> read_verified_model(const std::filesystem::path& path,
                                         const std::string& name = "");

// read_verified_model + parse + XNNPACK build of model `name` in model_dir(dir).
std::unique_ptr<XnnModel> load_verified_model(const std::string& dir, const std::string& name,
                                              int num_threads);

}  // namespace handflow::mp
