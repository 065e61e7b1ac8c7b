// The egocentric_swipe evaluation end to end on short synthetic sequences (quick mode), with
// thresholds looser than the targets so that the test checks the whole chain works, not
// the last decimal.
#include <gtest/gtest.h>

#include <cstdio>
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
  // without the data (without it their value is NaN and the note says why); the note counts
  // the images judged, which must be the data README's 120.
  ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median")) << log.str();
  const std::string note = m.at("fingertip_error_px.ti1k_median").note;
  int judged = 0, labelled = 0;
  std::sscanf(note.c_str(), "%d of %d labelled images", &judged, &labelled);
  HF_REQUIRE_COUNT(judged, 120, "TI1K images judged (" + note + ")");
  EXPECT_EQ(labelled, 120) << note;
  EXPECT_LE(m.at("fingertip_error_px.ti1k_median").value, 20.0);
  EXPECT_GE(m.at("fingertip_error_px.ti1k_within_20px").value, 0.6);
  // The held-out half does not fall apart against the half the parameters were chosen on.
  ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median_odd"));
  ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median_even"));
  EXPECT_LE(m.at("fingertip_error_px.ti1k_median_odd").value, 20.0);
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

}  // namespace
