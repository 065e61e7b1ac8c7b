// Per-frame cost of the MediaPipe hands plugin's two model stages on one thread, as the nodes run
// them: mp_palm_detector (letterbox + palm_detection_lite + anchors/NMS/rects) and
// mp_hand_landmarks (warpAffine crop + hand_landmark_lite/full + mapping back), on a real TI1K
// image (a synthetic grey image when $HANDFLOW_DATA is absent). Targets (issue 7, idle machine):
// landmarks <= 4 ms, palm detector <= 8 ms. Models: scripts/fetch_mediapipe_models.sh.
// Built only when XNNPACK is found (benchmarks/CMakeLists.txt, `if(TARGET mp_runtime)`).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "plugins/mediapipe_hands/hand_landmarks.hpp"
#include "plugins/mediapipe_hands/palm_detector.hpp"

namespace {

cv::Mat test_image() {
  const char* data = std::getenv("HANDFLOW_DATA");
  const std::filesystem::path dir = data && *data ? data : HANDFLOW_SOURCE_DIR "/../shared/data";
  cv::Mat img = cv::imread((dir / "hands/ti1k/images/TI1K_IMAGE_0001.jpg").string());
  if (img.empty()) img = cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 130, 140));
  return img;
}

void BM_PalmDetector(benchmark::State& state) {
  const cv::Mat img = test_image();
  handflow::mp::PalmDetectorParams p;
  p.model = state.range(0) ? "full" : "lite";
  handflow::mp::PalmDetector det(p);
  for (auto _ : state) benchmark::DoNotOptimize(det.detect(img));
  state.SetLabel(p.model);
}
BENCHMARK(BM_PalmDetector)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_HandLandmarks(benchmark::State& state) {
  const cv::Mat img = test_image();
  const std::string model = state.range(0) ? "full" : "lite";
  handflow::mp::LandmarkModel lm(model, "", 1);
  handflow::mp::HandRect rect;  // the centre part of the image, rotated a little
  rect.center = {0.5f * img.cols, 0.5f * img.rows};
  rect.width = rect.height = 0.6f * img.rows;
  rect.rotation = 0.2f;
  for (auto _ : state) benchmark::DoNotOptimize(lm.run(img, rect));
  state.SetLabel(model);
}
BENCHMARK(BM_HandLandmarks)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
