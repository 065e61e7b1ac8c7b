#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/node_runner.hpp"
#include "nodes/hand/lack_fingertips.hpp"
#include "nodes/hand/lack_hand_locator.hpp"
#include "nodes/hand/lack_morphology.hpp"
#include "nodes/hand/lack_types.hpp"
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
  HandSegment seg{m, {100, 130}, 100, 700, {}};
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
  HandSegment full{cv::Mat(200, 200, CV_8UC1, cv::Scalar(255)), {100, 100}, 60, 700, {}};
  r.set("segment", full);  // the flood fill selected everything: undefined status
  r.step();
  EXPECT_TRUE(r.output("palm").empty());
  r.step();
  EXPECT_TRUE(r.output("palm").empty());
  r.set("segment", HandSegment{cv::Mat(10, 10, CV_16UC1, cv::Scalar(1)), {5, 5}, 5, 700, {}});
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

// The mask pool: a buffer comes back once nobody holds it, cleared where its last user wrote.
TEST(LackMaskPool, ReusesReleasedMasksOnlyAndClearsThem) {
  MaskPool pool;
  cv::Mat a = pool.zeros({64, 48}, {10, 10, 20, 20});
  a(cv::Rect(10, 10, 20, 20)).setTo(255);
  const uchar* a_data = a.data;
  cv::Mat held = pool.zeros({64, 48}, {0, 0, 64, 48});
  EXPECT_NE(held.data, a_data);
  a.release();
  cv::Mat b = pool.zeros({64, 48}, {0, 0, 5, 5});
  EXPECT_EQ(b.data, a_data) << "the released buffer is reused";
  EXPECT_EQ(cv::countNonZero(b), 0) << "and cleared";
  EXPECT_EQ(b.size(), cv::Size(64, 48));
  EXPECT_EQ(b.type(), CV_8UC1);
  b.release();
  cv::Mat other = pool.zeros({32, 16}, {0, 0, 32, 16});  // another size: a zeroed mask of it
  EXPECT_EQ(other.size(), cv::Size(32, 16));
  EXPECT_EQ(cv::countNonZero(other), 0);
  // More buffers held at once than the pool keeps: plain new masks, still zeroed.
  std::vector<cv::Mat> many;
  for (size_t i = 0; i < MaskPool::kCapacity + 3; ++i) {
    many.push_back(pool.zeros({64, 48}, {0, 0, 64, 48}));
    EXPECT_EQ(cv::countNonZero(many.back()), 0);
    many.back().setTo(255);
  }
  for (size_t i = 1; i < many.size(); ++i) EXPECT_NE(many[i].data, many[i - 1].data);
}

// The chain restricts its work to HandSegment::roi; the results must be the whole frame's.
TEST(LackHandRoi, RoiRestrictedWorkGivesTheWholeFrameResult) {
  const test::DrawnHand h = draw_hand();  // the forearm leaves the image at the bottom
  cv::Mat broken = h.mask.clone();
  broken.row(120).colRange(120, 200).setTo(0);  // breaks for the closing to repair
  cv::circle(broken, cv::Point(300, 300), 6, cv::Scalar(255), cv::FILLED);  // a blob at the edge
  HandSegment with_roi = test::segment_of(h), whole = test::segment_of(h);
  with_roi.mask = whole.mask = broken;
  with_roi.roi = cv::boundingRect(broken);
  // Morphology against the direct OpenCV calls on the whole frame, over several frames so the
  // pooled buffers are reused (nothing of a previous frame may remain).
  NodeRunner morph("type: lack_morphology\nparams: { dilate_px: 7, erode_px: 5, cut_px: 0 }");
  for (int shift : {0, 40, -30, 0}) {
    HandSegment in = with_roi;
    cv::Mat moved = cv::Mat::zeros(broken.size(), CV_8UC1);
    const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift, 0, 1, 0);
    cv::warpAffine(broken, moved, m, broken.size(), cv::INTER_NEAREST);
    in.mask = moved;
    in.roi = cv::boundingRect(moved);
    morph.set("segment", in);
    morph.step();
    const HandSegment& got = morph.output("segment").get<HandSegment>();
    cv::Mat want;
    cv::dilate(moved, want, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
    cv::erode(want, want, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    EXPECT_EQ(cv::countNonZero(got.mask != want), 0) << "shift " << shift;
    EXPECT_EQ(cv::countNonZero(got.mask(got.roi)), cv::countNonZero(got.mask)) << "roi bounds it";
  }
  // Each later stage: the same output with the roi as without it.
  const auto run = [&](const std::string& yaml, const HandSegment& seg, const char* out) {
    NodeRunner r(yaml);
    FingertipSet tips;
    tips.tips = {h.tip[0], h.tip[1], h.tip[2], h.tip[3], h.tip[4]};
    tips.depth_mm.assign(5, 700);
    for (const auto& in : r.spec().inputs) {
      if (in.name == "segment") r.set("segment", seg);
      if (in.name == "palm") r.set("palm", test::palm_of(h));
      if (in.name == "depth") r.set("depth", h.depth);
      if (in.name == "tips") r.set("tips", tips);
    }
    r.step();
    const Packet p = r.output(out);
    if (p.empty()) return std::string("empty");
    // a mask compares by its pixels, the rest by the JSON form
    if (std::string(out) == "segment") {
      std::vector<cv::Point> nz;
      cv::findNonZero(p.get<HandSegment>().mask, nz);
      nlohmann::json j = nlohmann::json::array();
      for (const cv::Point& q : nz) j.push_back({q.x, q.y});
      return j.dump();
    }
    return p.to_json().dump();
  };
  for (const auto& [yaml, out] :
       std::vector<std::pair<std::string, const char*>>{{"type: lack_palm_center", "palm"},
                                                        {"type: lack_fingertips", "tips"},
                                                        {"type: lack_finger_clusters", "clusters"},
                                                        {"type: lack_morphology", "segment"}}) {
    const std::string a = run(yaml, with_roi, out), b = run(yaml, whole, out);
    EXPECT_EQ(a, b) << yaml;
    EXPECT_GT(a.size(), 10u) << yaml << ": " << a;
  }
}

}  // namespace
}  // namespace hf::lack
