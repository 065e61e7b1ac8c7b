#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/node_runner.hpp"
#include "nodes/hand/lack_fingertips.hpp"
#include "nodes/hand/lack_hand_locator.hpp"
#include "nodes/hand/lack_morphology.hpp"
#include "tests/nodes/hand/drawn_hand.hpp"

namespace hf::lack {
namespace {

using test::draw_hand;

TEST(LackHandLocate, FindsTheHandNotTheDeskOrABall) {
  test::DrawnHand h = draw_hand();
  cv::Mat depth = h.depth.clone();
  // Crop the forearm so the hand ends inside the image, as the locator wants it whole.
  depth.rowRange(300, 320).setTo(1500);
  // A desk strip nearer than the hand, spanning the image (a plane, not an object)...
  depth.rowRange(310, 320).setTo(600);
  // ...and a ball (40 mm radius at 650 mm is 32 px with f = 525): no fingers, area ratio ~1.
  cv::circle(depth, cv::Point(270, 80), 32, cv::Scalar(650), cv::FILLED);
  NodeRunner r("type: lack_hand_locate");
  r.set("depth", depth);
  r.step();
  const HandSeed* s = r.get<HandSeed>("seed");
  ASSERT_NE(s, nullptr);
  EXPECT_FALSE(s->tracked);
  EXPECT_NEAR(s->point.x, h.palm.x, 8);
  EXPECT_NEAR(s->point.y, h.palm.y, 12);
  EXPECT_EQ(s->depth_mm, 700);
}

TEST(LackHandLocate, TracksThePreviousPalmAndReportsNoHandOnAnEmptyScene) {
  NodeRunner r("type: lack_hand_locate");
  r.set("depth", cv::Mat(240, 320, CV_16UC1, cv::Scalar(1500)));
  r.step();
  EXPECT_EQ(r.get<HandSeed>("seed"), nullptr);
  r.set("depth", cv::Mat(240, 320, CV_16UC1, cv::Scalar(1500)));
  r.set("palm", PalmCircle{{100, 120}, 20, 640});
  r.step();
  const HandSeed* s = r.get<HandSeed>("seed");
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->tracked);
  EXPECT_EQ(s->point, cv::Point2f(100, 120));
  EXPECT_EQ(s->depth_mm, 640);
  r.set("depth", cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)));
  EXPECT_THROW(r.step(), std::exception);
}

TEST(LackMorphology, ClosesGapsAndCutsMergedFingers) {
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::circle(m, cv::Point(100, 130), 25, cv::Scalar(255), cv::FILLED);
  cv::line(m, cv::Point(92, 120), cv::Point(92, 50), cv::Scalar(255), 8);
  cv::line(m, cv::Point(108, 120), cv::Point(108, 50), cv::Scalar(255), 8);
  m(cv::Rect(96, 60, 8, 40)).setTo(255);  // the dilation merged the two fingers
  m.row(80).colRange(88, 97).setTo(0);    // a one-pixel break in the left finger
  HandSegment seg{m, {100, 130}, 100, 700};
  NodeRunner r("type: lack_morphology\nparams: { dilate_px: 5, erode_px: 5, cut_px: 2 }");
  r.set("segment", seg);
  r.set("palm", PalmCircle{{100, 130}, 25, 700});
  FingertipSet tips;
  tips.tips = {{92, 46}, {108, 46}};
  tips.depth_mm = {700, 700};
  r.set("tips", tips);
  r.step();
  const cv::Mat& out = r.output("segment").get<HandSegment>().mask;
  EXPECT_EQ(out.at<uint8_t>(80, 92), 255) << "the break is closed";
  // Outside the palm disc the two fingers are separate regions again.
  cv::Mat fingers = out.clone();
  cv::circle(fingers, cv::Point(100, 130), 27, cv::Scalar(0), cv::FILLED);
  cv::Mat labels;
  EXPECT_EQ(cv::connectedComponents(fingers, labels, 4) - 1, 2);
  // Without tips only dilate/erode runs: the fingers stay merged.
  NodeRunner plain("type: lack_morphology");
  plain.set("segment", seg);
  plain.step();
  cv::Mat merged = plain.output("segment").get<HandSegment>().mask.clone();
  cv::circle(merged, cv::Point(100, 130), 27, cv::Scalar(0), cv::FILLED);
  EXPECT_EQ(cv::connectedComponents(merged, labels, 4) - 1, 1);
  NodeRunner empty("type: lack_morphology");
  empty.step();
  EXPECT_TRUE(empty.output("segment").empty());
}

TEST(LackPalmCenter, FindsTheDiscCentreOfADrawnHand) {
  const test::DrawnHand h = draw_hand();
  NodeRunner r("type: lack_palm_center");
  HandSegment seg = test::segment_of(h);
  seg.radius_px = 200;
  r.set("segment", seg);
  r.set("depth", h.depth);
  r.step();
  const PalmCircle* p = r.get<PalmCircle>("palm");
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->center.x, h.palm.x, 2.0);
  EXPECT_NEAR(p->center.y, h.palm.y, 3.0);
  EXPECT_NEAR(p->radius, h.palm_radius * 1.1, 2.5);
  EXPECT_EQ(p->depth_mm, 700);
}

TEST(LackPalmCenter, NegativeMaskEmptyInputAndWrongTypes) {
  NodeRunner r("type: lack_palm_center");
  HandSegment full{cv::Mat(200, 200, CV_8UC1, cv::Scalar(255)), {100, 100}, 60, 700};
  r.set("segment", full);  // the flood fill selected everything: undefined status
  r.step();
  EXPECT_TRUE(r.output("palm").empty());
  r.step();
  EXPECT_TRUE(r.output("palm").empty());
  r.set("segment", HandSegment{cv::Mat(10, 10, CV_16UC1, cv::Scalar(1)), {5, 5}, 5, 700});
  EXPECT_THROW(r.step(), std::exception);
}

TEST(LackFingertips, FiveTipsOnADrawnHandAndNoneOnTheForearm) {
  const test::DrawnHand h = draw_hand();
  NodeRunner r("type: lack_fingertips");
  r.set("segment", test::segment_of(h));
  r.set("palm", test::palm_of(h));
  r.set("depth", h.depth);
  r.step();
  const FingertipSet* t = r.get<FingertipSet>("tips");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->tips.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    double best = 1e9;
    for (const auto& q : t->tips) best = std::min(best, cv::norm(q - h.true_tip[i]));
    EXPECT_LT(best, 3.0) << "finger " << i;
  }
  for (float z : t->depth_mm) EXPECT_EQ(z, 700);
}

TEST(LackFingertips, HiddenFingersDepthSearchAndEmptyInputs) {
  const test::DrawnHand h = draw_hand({true, true, false, false, true});
  cv::Mat depth = h.depth.clone();
  // No depth reading at the thumb's tip: the search finds the nearest reading on the hand.
  cv::circle(depth, h.true_tip[0], 3, cv::Scalar(0), cv::FILLED);
  NodeRunner r("type: lack_fingertips");
  r.set("segment", test::segment_of(h));
  r.set("palm", test::palm_of(h));
  r.set("depth", depth);
  r.step();
  const FingertipSet* t = r.get<FingertipSet>("tips");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->tips.size(), 3u);
  for (float z : t->depth_mm) EXPECT_EQ(z, 700);
  r.step();
  EXPECT_TRUE(r.output("tips").empty());
  r.set("segment", test::segment_of(h));
  r.set("palm", test::palm_of(h));
  r.set("depth", cv::Mat(320, 320, CV_32FC1));
  EXPECT_THROW(r.step(), std::exception);
}

}  // namespace
}  // namespace hf::lack
