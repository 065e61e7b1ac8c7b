#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/hand_model_render.hpp"
#include "nodes/synth/realism.hpp"
#include "nodes/synth/render_dataset.hpp"
#include "tests/common/test_data.hpp"

namespace hf::synth {
namespace {

std::string data_dir() {
  return ::hf::data_dir().string();
}

// The data README: hands/skin-masks has 30 images with their masks.
constexpr int kSkinMaskImages = 30;

TEST(Realism, ReportPrintsRealAndSyntheticFigures) {
  std::ostringstream out;
  EXPECT_EQ(realism_report({"--data", data_dir(), "--frames", "3"}, out), 0);
  const std::string s = out.str();
  EXPECT_NE(s.find("synthetic_rgbd"), std::string::npos) << s;
  EXPECT_NE(s.find("synthetic_egocentric"), std::string::npos) << s;
  // The real row counts the images it read ("(no images found)" when there were none).
  const auto real = s.find("real: hands/skin-masks");
  ASSERT_NE(real, std::string::npos) << s;
  const int images = std::atoi(s.c_str() + s.find_first_not_of(' ', s.find("masks", real) + 5));
  HF_REQUIRE_COUNT(images, kSkinMaskImages, "skin-mask images");
  EXPECT_EQ(s.find("(no images found)"), std::string::npos) << s;
  std::ostringstream bad;
  EXPECT_EQ(realism_report({"--bogus", "1"}, bad), 2);
}

// The default synthetic frames are at least as hard as the real images: background pixels at
// least as often inside the skin rule (real median 25 %), hand pixels not more often (98 %).
TEST(Realism, SyntheticIsAtLeastAsHardAsReal) {
  RealismOptions o;
  o.data_dir = data_dir();
  o.frames = 8;
  o.max_real_images = 30;
  const auto rows = measure_realism(o);
  ASSERT_EQ(rows.size(), 4u);
  HF_REQUIRE_COUNT(rows[0].images, o.max_real_images, "skin-mask images");
  EXPECT_NEAR(rows[0].median.hand, 0.98, 0.01);
  EXPECT_NEAR(rows[0].median.background, 0.25, 0.01);
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GE(rows[i].median.background, rows[0].median.background - 0.02) << rows[i].source;
    EXPECT_LE(rows[i].median.hand, rows[0].median.hand + 0.01) << rows[i].source;
    EXPECT_GT(rows[i].median.hand, 0.85) << rows[i].source;
  }
}

TEST(RenderDataset, WritesFramesAndTruthThatDatasetSourceReplays) {
  const auto dir = std::filesystem::temp_directory_path() / "handflow_synth_dataset";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(render_dataset({"rgbd", "palm_pose", dir.string(), "--frames", "3", "--seed", "4"}), 0);
  const cv::Mat depth = cv::imread((dir / "depth" / "000001.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(depth.empty());
  EXPECT_EQ(depth.type(), CV_16UC1);
  std::ifstream truth(dir / "truth.jsonl");
  int lines = 0;
  for (std::string l; std::getline(truth, l);) ++lines;
  EXPECT_EQ(lines, 3);

  NodeRunner r("type: dataset_source\nparams: { dir: \"" + dir.string() + "\" }");
  ASSERT_TRUE(r.step());
  ASSERT_TRUE(r.step());
  const cv::Mat color = cv::imread((dir / "color" / "000001.png").string(), cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(r.output("color").get<cv::Mat>(), color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(r.output("depth").get<cv::Mat>(), depth, cv::NORM_INF), 0);
  EXPECT_TRUE(r.output("left").empty());
  const GroundTruth& g = r.output("truth").get<GroundTruth>();
  EXPECT_EQ(g.frame, 1);
  EXPECT_TRUE(g.hand_present);
  ASSERT_TRUE(r.step());
  EXPECT_FALSE(r.step());
  std::filesystem::remove_all(dir);
}

TEST(RenderDataset, RejectsBadArguments) {
  EXPECT_EQ(render_dataset({"rgbd", "palm_pose"}), 2);
  EXPECT_EQ(render_dataset({"sonar", "palm_pose", "/tmp/x"}), 2);
  EXPECT_EQ(render_dataset({"egocentric", "occlusion_1", "/tmp/x"}), 2);
  EXPECT_EQ(render_dataset({"rgbd", "palm_pose", "/tmp/x", "--frames"}), 2);
}

TEST(HandModelRender, DrawsTheModelFromTheAngles) {
  NodeRunner r("type: hand_model_render\nparams: { view: front }");
  r.set("angles", open_hand());
  ASSERT_TRUE(r.step());
  const cv::Mat open = r.output("image").get<cv::Mat>();
  EXPECT_EQ(open.size(), cv::Size(320, 320));
  r.set("angles", occlusion_posture(0));
  ASSERT_TRUE(r.step());
  const cv::Mat fist = r.output("image").get<cv::Mat>();
  // A fist covers less of the image than an open hand.
  auto covered = [](const cv::Mat& img) {
    cv::Mat g;
    cv::inRange(img, cv::Scalar(0, 0, 100), cv::Scalar(255, 255, 255), g);
    return cv::countNonZero(g);
  };
  EXPECT_LT(covered(fist), 0.8 * covered(open));
  EXPECT_GT(covered(fist), 500);
}

}  // namespace
}  // namespace hf::synth
