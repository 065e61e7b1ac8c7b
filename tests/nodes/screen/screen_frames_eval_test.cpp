// `handflow eval graphs/egocentric_swipe_screen_frames.yaml`: its metrics on constructed frames
// with hand-made labels whose errors are known, and on every real frame of the data folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "nodes/eval/evaluator.hpp"
#include "tests/common/test_data.hpp"
#include "tests/nodes/screen/constructed_screens.hpp"

namespace {

const std::string kGraph =
    std::string(HANDFLOW_SOURCE_DIR) + "/graphs/egocentric_swipe_screen_frames.yaml";

hf::eval::Metrics evaluate(std::ostringstream& log) {
  const hf::eval::Evaluator* ev = hf::eval::find_evaluator("egocentric_swipe_screen_frames");
  EXPECT_NE(ev, nullptr);
  hf::eval::EvalOptions opts;
  opts.graph.graph = kGraph;
  opts.log = &log;
  return ev->run(opts);
}

struct ScopedEnv {
  std::string name;
  ScopedEnv(const std::string& n, const std::string& v) : name(n) {
    setenv(n.c_str(), v.c_str(), 1);
  }
  ~ScopedEnv() { unsetenv(name.c_str()); }
};

TEST(ScreenFramesEval, MetricsOfKnownErrors) {
  // Two frames: a laptop (found within 2 px of kLit, as display_quad_test checks) labelled with
  // its top-left corner 30 px off, and a room without a display. So: 1 of 2 found, that one is
  // a wrong quad, 3 of the 8 corners within 5 px.
  const auto dir =
      std::filesystem::temp_directory_path() / ("handflow-screen-eval-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / "a.png").string(), screen_test::laptop_scene(screen_test::kLit));
  screen_test::Canvas empty(cv::Size(800, 600), cv::Scalar(175, 180, 185));
  cv::imwrite((dir / "b.png").string(), empty.image(1));
  const auto& q = screen_test::kLit;
  std::ofstream((dir / "labels.json"))
      << "{\"frames\": {\"a.png\": {\"corners\": [[" << q[0].x + 30 << "," << q[0].y << "],["
      << q[1].x << "," << q[1].y << "],[" << q[2].x << "," << q[2].y << "],[" << q[3].x << ","
      << q[3].y << "]], \"uncertain\": [true, false, false, false]},"
      << " \"b.png\": {\"corners\": [[1,1],[2,1],[2,2],[1,2]]}}}";
  const ScopedEnv frames("HANDFLOW_SCREEN_FRAMES", (dir / "*.png").string());
  const ScopedEnv labels("HANDFLOW_SCREEN_LABELS", (dir / "labels.json").string());
  std::ostringstream log;
  const hf::eval::Metrics m = evaluate(log);
  EXPECT_DOUBLE_EQ(m.at("screen_frames.detection_rate").value, 0.5) << log.str();
  EXPECT_DOUBLE_EQ(m.at("screen_frames.wrong_quad_rate").value, 0.5) << log.str();
  EXPECT_DOUBLE_EQ(m.at("screen_frames.within_5px").value, 3.0 / 8) << log.str();
  // Certain corners: a's three other ones (within) and b's four (missed).
  EXPECT_DOUBLE_EQ(m.at("screen_frames.within_5px.certain").value, 3.0 / 7) << log.str();
  // The median of a's corner errors (~28, ~1, ~1, ~1): one of the small ones.
  EXPECT_LT(m.at("screen_frames.corner_error_px.median").value, 2.0) << log.str();
  EXPECT_NE(log.str().find("a.png: "), std::string::npos);
  EXPECT_NE(log.str().find("WRONG"), std::string::npos);
  EXPECT_NE(log.str().find("b.png: no screen"), std::string::npos);

  // A frame without a label is an error, not a frame left out.
  std::ofstream((dir / "labels.json"))
      << "{\"frames\": {\"a.png\": {\"corners\": [[1,1],[2,1],[2,2],[1,2]]}}}";
  try {
    evaluate(log);
    FAIL() << "an unlabelled frame was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("'b.png' has no label"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ScreenFramesEval, EveryRealFrameIsLabelledAndJudged) {
  HF_REQUIRE_DATA(frames, "esp32-cam/screen-frames");
  std::vector<std::string> files;
  cv::glob((frames / "*.jpg").string(), files, false);
  ASSERT_GE(files.size(), 8u) << "the data README lists 8 screen frames";
  std::ostringstream log;
  const hf::eval::Metrics m = evaluate(log);
  const std::string note = m.at("screen_frames.detection_rate").note;
  EXPECT_NE(note.find("of " + std::to_string(files.size()) + " frames"), std::string::npos) << note;
  for (const auto& f : files)
    EXPECT_NE(log.str().find(std::filesystem::path(f).filename().string() + ": "),
              std::string::npos)
        << f << " not judged\n"
        << log.str();
}

}  // namespace
