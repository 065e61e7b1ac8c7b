#include <gtest/gtest.h>

#include <filesystem>

#include "nodes/eval/ng2014_eval.hpp"

namespace hf::eval {
namespace {

// The whole graph on short sequences (quick): conservative bounds, well above the issue's
// targets, which the full evaluation reports against.
TEST(Ng2014Eval, QuickRunOnSyntheticStereo) {
  ASSERT_TRUE(std::filesystem::exists("graphs/ng2014_stereo_ar.yaml"));
  EvalOptions o;
  o.graph.graph = "graphs/ng2014_stereo_ar.yaml";
  o.quick = true;
  const Metrics m = ng2014_evaluate(o);
  for (const char* k :
       {"pose_translation_error_mm.median", "pose_rotation_error_deg.median",
        "palm_middle_distance_error_mm.median", "cube_reprojection_error_px.median",
        "detection_rate.palm_pose", "false_hand_rate.no_hand", "false_hand_rate.distractors"})
    ASSERT_TRUE(m.count(k)) << k;
  EXPECT_GE(m.at("detection_rate.palm_pose").value, 0.4);
  EXPECT_LE(m.at("pose_translation_error_mm.median").value, 15);
  EXPECT_LE(m.at("pose_rotation_error_deg.median").value, 15);
  EXPECT_LE(m.at("palm_middle_distance_error_mm.median").value, 10);
  EXPECT_LE(m.at("cube_reprojection_error_px.median").value, 25);
  EXPECT_EQ(m.at("false_hand_rate.no_hand").value, 0);
  EXPECT_EQ(m.at("false_hand_rate.distractors").value, 0);
}

}  // namespace
}  // namespace hf::eval
