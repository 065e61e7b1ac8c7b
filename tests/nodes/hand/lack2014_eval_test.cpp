// End to end: `handflow eval` of the Lack 2014 graph in its quick form (2 repetitions per
// occlusion sequence, 200 frames of lateral_bend, 60 of no_hand) through the headless variant
// (the same chain and evaluator, without rendering). Thresholds are conservative: they catch a
// broken chain, not a missed issue target (the full run is recorded in benchmarks/README.md).
#include <gtest/gtest.h>

#include <sstream>

#include "nodes/eval/evaluator.hpp"

namespace hf::eval {
namespace {

TEST(Lack2014Eval, QuickRunProducesTheIssueMetricsWithSaneValues) {
  const Evaluator* ev = find_evaluator("lack2014_hand_pose");
  ASSERT_NE(ev, nullptr);
  EvalOptions opts;
  opts.graph.graph = "graphs/lack2014_hand_pose.headless.yaml";
  opts.quick = true;
  std::ostringstream log;
  opts.log = &log;
  const Metrics m = ev->run(opts);
  for (const char* name : {"finger_id_success.occlusion_1", "finger_id_success.occlusion_2",
                           "finger_id_success.occlusion_3", "finger_id_success.occlusion_4",
                           "angle_mae_deg.base", "angle_mae_deg.middle", "angle_mae_deg.top",
                           "fingertip_error_px.median", "palm_error_px.median",
                           "false_hand_rate.no_hand", "finger_id_success_every_frame.occlusion_1"})
    ASSERT_TRUE(m.count(name)) << name;
  EXPECT_GE(m.at("finger_id_success.occlusion_1").value, 0.5);
  double mean_id = 0;
  for (int k = 1; k <= 4; ++k)
    mean_id += m.at("finger_id_success.occlusion_" + std::to_string(k)).value / 4;
  EXPECT_GE(mean_id, 0.75);
  EXPECT_LE(m.at("fingertip_error_px.median").value, 4.0);
  EXPECT_LE(m.at("palm_error_px.median").value, 6.0);
  EXPECT_GE(m.at("fingertip_detection_rate").value, 0.85);
  // The stricter reading can only fail more repetitions.
  for (int k = 1; k <= 4; ++k) {
    const std::string seq = "occlusion_" + std::to_string(k);
    EXPECT_LE(m.at("finger_id_success_every_frame." + seq).value,
              m.at("finger_id_success." + seq).value);
  }
  EXPECT_LE(m.at("angle_mae_deg.base").value, 20.0);
  EXPECT_LE(m.at("angle_mae_deg.middle").value, 25.0);
  EXPECT_LE(m.at("angle_mae_deg.top").value, 25.0);
  EXPECT_LE(m.at("false_hand_rate.no_hand").value, 0.05);
  EXPECT_NE(log.str().find("occlusion_4"), std::string::npos);
}

}  // namespace
}  // namespace hf::eval
