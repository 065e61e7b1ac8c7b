// The Lack 2014 chain on real Intel SR305 depth (../shared/data/hands/depth-sr305/) through
// graphs/lack2014_hand_pose.sr305.yaml: every recorded sequence runs through the whole graph;
// on the open-spread-palm sequence five fingertips are found (issue target: at least 7 of its 8
// frames), with the palm centre on the hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "nodes/depth/depth_png_source.hpp"
#include "nodes/eval/evaluator.hpp"
#include "nodes/hand/lack_types.hpp"
#include "tests/common/test_data.hpp"

namespace hf::lack {
namespace {

struct FrameResult {
  bool five_tips = false, palm_on_hand = false;
};

// The hand, independently of the chain's segmentation: the 8-connected region of readings within
// 10 cm of the depth at the palm centre that contains it. The palm is on the hand when that
// region is hand-sized (not the body: under a fifth of the image) and holds the palm centre; the
// fingertips count when there are five, each on that region (within 3 px), 8 px apart.
FrameResult judge(const cv::Mat& depth, const PalmCircle* palm, const FingertipSet* tips) {
  FrameResult r;
  if (!palm) return r;
  const cv::Point c(cvRound(palm->center.x), cvRound(palm->center.y));
  const uint16_t dc = depth.at<uint16_t>(c);
  if (dc == 0) return r;
  cv::Mat band = (depth > 0) & (cv::abs(depth - dc) < 100);
  band.convertTo(band, CV_8UC1);
  cv::Mat labels;
  cv::connectedComponents(band, labels, 8, CV_32S);
  const int hand = labels.at<int>(c);
  cv::Mat region = labels == hand;
  const int area = cv::countNonZero(region);
  r.palm_on_hand = hand > 0 && area > 2000 && area < static_cast<int>(depth.total() / 5);
  if (!r.palm_on_hand || !tips || tips->tips.size() != 5) return r;
  cv::Mat near;
  cv::dilate(region, near, cv::Mat(), cv::Point(-1, -1), 3);
  bool ok = true;
  for (size_t i = 0; i < 5; ++i) {
    const cv::Point t(cvRound(tips->tips[i].x), cvRound(tips->tips[i].y));
    ok = ok && near.at<uint8_t>(t) > 0;
    for (size_t j = i + 1; j < 5; ++j) ok = ok && cv::norm(tips->tips[i] - tips->tips[j]) > 8;
  }
  r.five_tips = ok;
  return r;
}

std::map<std::string, int> annotated_labels(const std::filesystem::path& root) {
  std::map<std::string, int> out;
  std::ifstream in(root / "annotations.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string dir;
    int label = -1;
    if (s >> dir >> label) out[dir] = label;
  }
  return out;
}

TEST(LackSr305, OpenPalmFiveFingertipsAndEverySequenceRuns) {
  HF_REQUIRE_DATA(root, "hands/depth-sr305");
  const auto labels = annotated_labels(root);
  // The data README: 19 depth PNGs in two sequences, the open spread palm among them.
  int sequences = 0, frames = 0;
  bool open_palm_ran = false;
  for (const auto& e : std::filesystem::directory_iterator(root)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    const auto files = depth_png_files(e.path());
    ++sequences;
    eval::EvalOptions opts;
    opts.graph.graph = "graphs/lack2014_hand_pose.sr305.yaml";
    const eval::Collected c = eval::run_collect(opts, {"camera.dir=" + e.path().string()},
                                                {"camera.depth", "palm.palm", "tips.tips"});
    ASSERT_EQ(c.size(), files.size()) << name;
    frames += static_cast<int>(c.size());
    int five = 0, on_hand = 0;
    for (const auto& f : c) {
      const cv::Mat& depth = f.at("camera.depth").get<cv::Mat>();
      const FrameResult r = judge(depth, f.at("palm.palm").get_if<PalmCircle>(),
                                  f.at("tips.tips").get_if<FingertipSet>());
      five += r.palm_on_hand && r.five_tips;
      on_hand += r.palm_on_hand;
    }
    std::cout << name << " (gesture " << (labels.count(name) ? labels.at(name) : -1)
              << "): " << c.size() << " frames, palm on the hand in " << on_hand
              << ", five fingertips in " << five << "\n";
    if (name == "20210326-230536") {
      open_palm_ran = true;
      ASSERT_EQ(labels.count(name) ? labels.at(name) : -1, 1)
          << "the annotation (annotations.txt) calls it the open spread palm";
      EXPECT_EQ(c.size(), 8u);
      // The target: at least 7 of 8. Frames 6 and 7 point the fingers down with the
      // forearm raised towards the camera, wider in the image than the palm; the graph's
      // candidate_ratio 0.8 keeps the palm's distance peak a candidate (see the graph). Frame 6
      // still gives only three tips (palm centre on the palm, two of the fingers missed).
      EXPECT_GE(five, 7) << name << ": five fingertips in " << five << " of 8 (target 7)";
    }
    EXPECT_GE(on_hand, static_cast<int>(c.size()) - 2) << name;
  }
  HF_REQUIRE_COUNT(sequences, 2, "SR305 sequences");
  HF_REQUIRE_COUNT(frames, 19, "SR305 depth frames");
  EXPECT_TRUE(open_palm_ran) << "the open-palm sequence 20210326-230536 is missing from " << root;
}

}  // namespace
}  // namespace hf::lack
