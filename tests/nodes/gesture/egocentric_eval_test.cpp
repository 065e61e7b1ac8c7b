// The egocentric_swipe evaluation end to end on short synthetic sequences (quick mode), with
// thresholds looser than the targets so that the test checks the whole chain works, not
// the last decimal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "nodes/eval/egocentric_eval.hpp"
#include "nodes/eval/evaluator.hpp"
#include "tests/common/test_data.hpp"

namespace {

TEST(EgocentricEval, QuickRunMeetsConservativeThresholds) {
  const hf::eval::Evaluator* ev = hf::eval::find_evaluator("egocentric_swipe");
  ASSERT_NE(ev, nullptr);
  hf::eval::EvalOptions opts;
  opts.graph.graph = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/egocentric_swipe.yaml";
  opts.graph.threads = 2;
  opts.quick = true;
  std::ostringstream log;
  opts.log = &log;
  const hf::eval::Metrics m = ev->run(opts);
  ASSERT_TRUE(m.count("swipe_accuracy")) << log.str();
  EXPECT_GE(m.at("swipe_accuracy").value, 0.75) << log.str();
  EXPECT_LE(m.at("swipe_false_alarms.hover").value, 4.0) << log.str();
  EXPECT_LE(m.at("swipe_false_alarms.wander").value, 4.0) << log.str();
  EXPECT_LE(m.at("screen_corner_error_px.median").value, 5.0);
  EXPECT_LE(m.at("fingertip_error_px.median").value, 8.0);
  EXPECT_GE(m.at("fingertip_detection_rate").value, 0.6);
  // Real TI1K images: the adaptive skin mask and the pad centre. The metrics are there with or
  // without the data (without it their value is NaN and the note says why); the notes count
  // the images and clip frames judged, which must be the data README's 120 and 3 x 50.
  ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median")) << log.str();
  const std::string note = m.at("fingertip_error_px.ti1k_median").note;
  int judged = 0, clip_frames = 0;
  std::sscanf(note.c_str(), "%d labelled images", &judged);
  HF_REQUIRE_COUNT(judged, 120, "TI1K images judged (" + note + ")");
  ASSERT_TRUE(m.count("fingertip_error_px.ti1k_clips_median"));
  const std::string clips_note = m.at("fingertip_error_px.ti1k_clips_median").note;
  std::sscanf(clips_note.c_str(), "%d labelled clip frames", &clip_frames);
  HF_REQUIRE_COUNT(clip_frames, 150, "TI1K clip frames judged (" + clips_note + ")");
  EXPECT_LE(m.at("fingertip_error_px.ti1k_median").value, 20.0);
  EXPECT_GE(m.at("fingertip_error_px.ti1k_within_20px").value, 0.6);
  // The held-out part does not fall apart against the part the parameters were chosen on.
  ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median_heldout"));
  ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median_tuning"));
  EXPECT_LE(m.at("fingertip_error_px.ti1k_median_heldout").value, 20.0);
}

TEST(EgocentricEval, RealGraphSitsNextToTheGraph) {
  EXPECT_EQ(hf::eval::real_graph_path("graphs/egocentric_swipe.yaml"),
            "graphs/egocentric_swipe_real.yaml");
}

TEST(EgocentricEval, VideoGraphIsUsedOnlyWhereOneExists) {
  const std::string g = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/";
  EXPECT_EQ(hf::eval::video_graph_path(g + "egocentric_swipe.mediapipe_real.yaml"),
            g + "egocentric_swipe.mediapipe_real_video.yaml");
  EXPECT_EQ(hf::eval::video_graph_path(g + "egocentric_swipe_real.yaml"),
            g + "egocentric_swipe_real_video.yaml");
  EXPECT_EQ(hf::eval::video_graph_path(g + "no_such_graph_real.yaml"),
            g + "no_such_graph_real.yaml");
}

TEST(EgocentricEval, EgoGestARTuningSplit) {
  EXPECT_TRUE(hf::eval::egogestar_tuning(true, "1", 0));
  EXPECT_TRUE(hf::eval::egogestar_tuning(true, "2", 5));
  EXPECT_FALSE(hf::eval::egogestar_tuning(true, "3", 0));
  EXPECT_FALSE(hf::eval::egogestar_tuning(true, "4", 0));
  int tuning = 0;
  for (int i = 0; i < 9; ++i) tuning += hf::eval::egogestar_tuning(false, "1", i);
  EXPECT_EQ(tuning, 5);  // of the 9 non-swipe videos: the 1st, 3rd, 5th, 7th, 9th
}

// The TI1K split is by recording: images in two contiguous ranges (neighbouring images are
// frames of one session, near-duplicates), each clip wholly on one side; both sides hold images
// and clips. Checked on every file of the data folder, not a list.
TEST(EgocentricEval, TI1KSplitNeverPutsOneRecordingOnBothSides) {
  HF_REQUIRE_DATA(dir, "hands/ti1k");
  std::vector<std::string> images;
  for (const auto& e : std::filesystem::directory_iterator(dir / "images"))
    images.push_back(e.path().filename().string());
  std::sort(images.begin(), images.end());
  ASSERT_GE(images.size(), 100u);
  // In name order the tuning images are a prefix: one cut, no interleaving.
  size_t cut = 0;
  while (cut < images.size() && hf::eval::ti1k_tuning(images[cut])) ++cut;
  EXPECT_GT(cut, 0u);
  EXPECT_LT(cut, images.size());
  for (size_t i = cut; i < images.size(); ++i)
    EXPECT_FALSE(hf::eval::ti1k_tuning(images[i])) << images[i] << " after the cut at " << cut;
  int clips[2] = {};
  for (const auto& e : std::filesystem::directory_iterator(dir / "clips")) {
    if (e.path().extension() != ".mp4") continue;
    // A clip and its label file go together.
    const auto labels = std::filesystem::path(e.path()).replace_extension(".txt");
    ASSERT_TRUE(std::filesystem::exists(labels)) << labels;
    EXPECT_EQ(hf::eval::ti1k_tuning(e.path().filename().string()),
              hf::eval::ti1k_tuning(labels.filename().string()));
    ++clips[hf::eval::ti1k_tuning(e.path().filename().string()) ? 0 : 1];
  }
  EXPECT_GE(clips[0], 1);
  EXPECT_GE(clips[1], 1);
  // Names that are no TI1K image are no tuning image.
  EXPECT_FALSE(hf::eval::ti1k_tuning("TI1K_IMAGE_.jpg"));
  EXPECT_FALSE(hf::eval::ti1k_tuning("TI1K_IMAGE_00x1.jpg"));
}

// EgoGestAR: each video is one recording; both sides get swipes of every direction and
// non-swipe videos, over every video in the folder.
TEST(EgocentricEval, EgoGestARSplitHasEveryDirectionOnBothSides) {
  HF_REQUIRE_DATA(dir, "hands/egogestar");
  std::vector<std::string> videos;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".mp4") videos.push_back(e.path().stem().string());
  std::sort(videos.begin(), videos.end());
  std::map<std::string, int> side[2];
  int other_index = 0;
  for (const auto& v : videos) {
    const auto a = v.find('_'), b = v.rfind('_');
    const std::string label = v.substr(a + 1, b - a - 1), number = v.substr(b + 1);
    const bool is_swipe = label == "left" || label == "right" || label == "up" || label == "down";
    const bool tuning = hf::eval::egogestar_tuning(is_swipe, number, is_swipe ? 0 : other_index++);
    ++side[tuning ? 0 : 1][is_swipe ? label : "other"];
  }
  for (int k = 0; k < 2; ++k)
    for (const char* l : {"left", "right", "up", "down", "other"})
      EXPECT_GE(side[k][l], 1) << l << " on side " << k;
}

}  // namespace
