// The SR305 evaluation (nodes/eval/sr305_eval.hpp): the scoring on hand-made predictions, the
// label reader's errors, and, with the real data, the whole evaluation against the issue's floor.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "nodes/eval/evaluator.hpp"
#include "nodes/eval/sr305_eval.hpp"
#include "tests/common/test_data.hpp"

namespace hf::eval {
namespace {

TEST(Sr305Eval, ScoresNamesOnTheLabelledTips) {
  FingertipLabel l;
  l[0] = cv::Point2d(100, 100);
  l[1] = cv::Point2d(140, 60);
  l[2] = cv::Point2d(170, 50);
  l[3] = cv::Point2d(200, 60);
  l[4] = cv::Point2d(230, 80);
  FingertipPrediction p;
  p[0] = cv::Point2d(102, 100);  // right, 2 px off
  p[1] = cv::Point2d(168, 52);   // on the middle finger: wrong
  p[3] = cv::Point2d(200, 85);   // nearest the ring but 25 px off: wrong
  p[4] = cv::Point2d(230, 80);   // right
  NumberingScore s;
  EXPECT_EQ(score_frame(l, p, s), 2);
  EXPECT_EQ(s.labelled, 5);
  EXPECT_EQ(s.named_right, 2);
  EXPECT_EQ(s.wrong, 2);
  EXPECT_EQ(s.five_frames, 1);
  EXPECT_EQ(s.five_right, 0);
  ASSERT_EQ(s.tip_err.size(), 2u);
  EXPECT_DOUBLE_EQ(s.tip_err[0], 2);
  EXPECT_DOUBLE_EQ(s.tip_err[1], 0);
  // All five right: a five-finger frame counted right. A finger reported on a frame where no
  // finger is labelled is wrong.
  FingertipPrediction all;
  for (int k = 0; k < 5; ++k) all[k] = *l[k];
  EXPECT_EQ(score_frame(l, all, s), 5);
  EXPECT_EQ(s.five_right, 1);
  EXPECT_EQ(score_frame(FingertipLabel{}, p, s), 0);
  EXPECT_EQ(s.wrong, 2 + 4);
  EXPECT_EQ(s.five_frames, 2);
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

TEST(Sr305Eval, LabelReaderNamesWhatIsWrong) {
  const auto ok =
      write("hf_sr305_ok.json",
            R"({"frames": {"a/0.png": {"thumb": [1, 2], "little": [3.5, 4]}, "a/20.png": {}}})");
  const auto l = read_fingertip_labels(ok);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(*l.at("a/0.png")[0], cv::Point2d(1, 2));
  EXPECT_FALSE(l.at("a/0.png")[1].has_value());
  EXPECT_EQ(*l.at("a/0.png")[4], cv::Point2d(3.5, 4));
  EXPECT_FALSE(l.at("a/20.png")[0].has_value());
  const auto expect_error = [](const std::string& text, const std::string& what) {
    const auto p = write("hf_sr305_bad.json", text);
    try {
      read_fingertip_labels(p);
      ADD_FAILURE() << "no error for " << text;
    } catch (const RuntimeError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"frames": {"a/0.png": {"pinky": [1, 2]}}})", "unknown finger 'pinky'");
  expect_error(R"({"frames": {"a/0.png": {"thumb": [1]}}})", "thumb is not [x, y]");
  expect_error(R"({"labels": {}})", "no \"frames\" object");
  expect_error(R"({"frames": )", "is not JSON");
  EXPECT_THROW(read_fingertip_labels("/nonexistent/labels.json"), RuntimeError);
}

TEST(Sr305Eval, RealFramesMeetTheFloorAndTheDepthMatches) {
  HF_REQUIRE_DATA(root, "hands/depth-sr305");
  const Evaluator* ev = find_evaluator("lack2014_hand_pose_sr305");
  ASSERT_NE(ev, nullptr);
  EvalOptions opts;
  opts.graph.graph = "graphs/lack2014_hand_pose.sr305.yaml";
  opts.quick = true;
  std::ostringstream log;
  opts.log = &log;
  const Metrics m = ev->run(opts);
  for (const char* name : {"sr305.numbered_fingers_rate", "sr305.fingertip_error_px.median",
                           "sr305.wrong_names", "sr305.depth.rim_holes.rel_diff"})
    ASSERT_TRUE(m.count(name)) << name;
  // Floors below what the chain reaches (0.44 over both sequences, 6 wrong names; before issue
  // 24: 0.08 and 51): they catch a regression, not the issue's targets.
  EXPECT_GE(m.at("sr305.numbered_fingers_rate").value, 0.35);
  EXPECT_LE(m.at("sr305.wrong_names").value, 12);
  EXPECT_LE(m.at("sr305.fingertip_error_px.median").value, 6);
  for (const char* s :
       {"rim_holes", "inner_holes", "palm_noise_mm", "step_mm", "flying", "edge_gap"})
    EXPECT_LE(m.at(std::string("sr305.depth.") + s + ".rel_diff").value, 0.3) << s;
  EXPECT_NE(log.str().find("20210326-230536/30.png"), std::string::npos);
}

}  // namespace
}  // namespace hf::eval
