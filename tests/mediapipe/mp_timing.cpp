// Timing of the MediaPipe models on the XNNPACK runtime: median and 90th percentile of one
// invoke() for each model and thread count. Not a test (timings on shared machines are noise);
// run by hand: mp_timing [iterations]. Models: scripts/fetch_mediapipe_models.sh.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "plugins/mediapipe_hands/xnn_model.hpp"

namespace {

std::filesystem::path model_dir() {
  if (const char* dir = std::getenv("HANDFLOW_MODEL_DIR"); dir && *dir) return dir;
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home ? home : ".") / ".cache/handflow/mediapipe";
}

}  // namespace

int main(int argc, char** argv) {
  const int iterations = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
  const char* models[] = {"hand_landmark_lite.tflite", "palm_detection_lite.tflite",
                          "hand_landmark_full.tflite", "palm_detection_full.tflite"};
  int status = 0;
  for (const char* name : models) {
    const auto path = model_dir() / name;
    if (!std::filesystem::exists(path)) {
      std::fprintf(stderr, "%s missing: run %s/scripts/fetch_mediapipe_models.sh\n", path.c_str(),
                   HANDFLOW_SOURCE_DIR);
      status = 1;
      continue;
    }
    for (int threads : {1, 2}) {
      auto model = handflow::mp::XnnModel::from_file(path.string(), threads);
      auto input = model->input();
      for (size_t i = 0; i < input.size(); ++i) input[i] = static_cast<float>(i % 251) / 250.0f;
      for (int i = 0; i < 10; ++i) model->invoke();  // warm caches and the thread pool
      std::vector<double> ms;
      for (int i = 0; i < iterations; ++i) {
        const auto start = std::chrono::steady_clock::now();
        model->invoke();
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
      }
      std::sort(ms.begin(), ms.end());
      std::printf("%-28s threads=%d  median %6.2f ms  p90 %6.2f ms  (n=%d)\n", name, threads,
                  ms[ms.size() / 2], ms[ms.size() * 9 / 10], iterations);
    }
  }
  return status;
}
