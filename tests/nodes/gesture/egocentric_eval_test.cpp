// The egocentric_swipe evaluation end to end on short synthetic sequences (quick mode), with
// thresholds looser than the targets so that the test checks the whole chain works, not
// the last decimal.
#include <gtest/gtest.h>

#include <sstream>

#include "nodes/eval/egocentric_eval.hpp"
#include "nodes/eval/evaluator.hpp"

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
  EXPECT_GE(m.at("swipe_accuracy").value, 0.75);
  EXPECT_LE(m.at("swipe_false_alarms.hover").value, 4.0);
  EXPECT_LE(m.at("swipe_false_alarms.wander").value, 4.0);
  EXPECT_LE(m.at("screen_corner_error_px.median").value, 5.0);
  EXPECT_LE(m.at("fingertip_error_px.median").value, 8.0);
  EXPECT_GE(m.at("fingertip_detection_rate").value, 0.6);
  // Real TI1K images (when ../shared/data is there): the adaptive skin mask and the pad centre.
  if (m.count("fingertip_error_px.ti1k_median")) {
    EXPECT_LE(m.at("fingertip_error_px.ti1k_median").value, 20.0);
    EXPECT_GE(m.at("fingertip_error_px.ti1k_within_20px").value, 0.6);
    // The held-out half does not fall apart against the half the parameters were chosen on.
    ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median_odd"));
    ASSERT_TRUE(m.count("fingertip_error_px.ti1k_median_even"));
    EXPECT_LE(m.at("fingertip_error_px.ti1k_median_odd").value, 20.0);
  }
}

TEST(EgocentricEval, RealGraphSitsNextToTheGraph) {
  EXPECT_EQ(hf::eval::real_graph_path("graphs/egocentric_swipe.yaml"),
            "graphs/egocentric_swipe_real.yaml");
}

}  // namespace
