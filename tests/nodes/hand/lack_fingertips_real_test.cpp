// lack_fingertips on what the real SR305 frames showed (issue 24): the forearm's end where the
// segmentation's depth band cut it, two fingers whose tips are closer than the thesis' 20 px /
// 10 degrees, and a wide end (the forearm) that is no finger.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "nodes/hand/lack_fingertips.hpp"

namespace hf::lack {
namespace {

constexpr double kDeg = CV_PI / 180;
const PalmCircle kPalm{{160, 150}, 30, 600};

cv::Point2f along(double deg, double r) {
  return kPalm.center + cv::Point2f(static_cast<float>(r * std::cos(deg * kDeg)),
                                    static_cast<float>(r * std::sin(deg * kDeg)));
}

// A depth map (mm) with a palm disc and fingers at 600 mm on no readings.
struct Scene {
  cv::Mat depth = cv::Mat(320, 320, CV_16UC1, cv::Scalar(0));
  Scene() { cv::circle(depth, kPalm.center, 33, cv::Scalar(600), cv::FILLED); }
  void finger(double deg, double to, int width = 10) {
    cv::line(depth, along(deg, 25), along(deg, to), cv::Scalar(600), width);
  }
  // The segment as lack_depth_segment cuts it: readings within 100 mm of the palm's.
  HandSegment segment() const {
    HandSegment s;
    s.mask = (depth > 0) & (depth < 700);
    s.seed = kPalm.center;
    s.radius_px = 300;
    s.depth_mm = 600;
    s.band_mm = 100;
    return s;
  }
};

int tips_near(const std::vector<cv::Point2f>& tips, cv::Point2f p, double px) {
  int n = 0;
  for (const auto& t : tips) n += cv::norm(t - p) < px;
  return n;
}

TEST(LackFingertipsReal, TheDepthBandsCutThroughTheForearmIsNoTip) {
  Scene s;
  for (double deg : {-150.0, -120.0, -90.0, -60.0, -20.0}) s.finger(deg, 80);
  // The forearm, 36 px wide, going down and away from the camera: 600 mm at the palm, 1 mm more
  // a pixel, so the band (700 mm) ends 100 px below the palm's edge while the arm goes on.
  for (int y = 150; y < 320; ++y)
    for (int x = 142; x <= 178; ++x)
      if (cv::norm(cv::Point2f(x, y) - kPalm.center) > 30)
        s.depth.at<uint16_t>(y, x) = static_cast<uint16_t>(600 + (y - 180));
  FingertipsParams p;
  p.max_width_factor = 0;  // the band-cut test alone
  const HandSegment seg = s.segment();
  const auto with = find_fingertips(seg, kPalm, p, &s.depth);
  const auto without = find_fingertips(seg, kPalm, p);
  const cv::Point2f cut(160, 280);  // the band ends at y = 280
  EXPECT_GE(tips_near(without, cut, 25), 1) << "without depth the cut's corners are tips";
  EXPECT_EQ(tips_near(with, cut, 25), 0);
  EXPECT_EQ(with.size(), 5u);
  for (double deg : {-150.0, -120.0, -90.0, -60.0, -20.0})
    EXPECT_EQ(tips_near(with, along(deg, 80), 8), 1) << deg;
  // The same with continuity_mm 0: no test, the corner comes back.
  p.continuity_mm = 0;
  EXPECT_GE(tips_near(find_fingertips(seg, kPalm, p, &s.depth), cut, 25), 1);
  // A real end against the background 150 mm behind it is kept: the readings outside jump.
  Scene b;
  b.depth.setTo(cv::Scalar(750));
  cv::circle(b.depth, kPalm.center, 33, cv::Scalar(600), cv::FILLED);
  for (double deg : {-150.0, -120.0, -90.0, -60.0, -20.0}) b.finger(deg, 80);
  HandSegment bs = b.segment();
  cv::Mat lab;
  cv::connectedComponents(bs.mask, lab, 8);
  bs.mask = lab == lab.at<int>(cv::Point(kPalm.center));
  EXPECT_EQ(find_fingertips(bs, kPalm, p, &b.depth).size(), 5u);
  p.continuity_mm = 20;
  EXPECT_EQ(find_fingertips(bs, kPalm, p, &b.depth).size(), 5u);
}

TEST(LackFingertipsReal, TwoCloseTipsWithAValleyBetweenThemStayTwo) {
  Scene s;
  // Middle and ring 8 degrees apart: tips 11 px apart, under 20 px and 10 degrees, but a valley
  // 20 px deep between them.
  s.finger(-94, 80, 8);
  s.finger(-86, 80, 8);
  s.finger(-20, 70);
  const HandSegment seg = s.segment();
  FingertipsParams p;
  const auto split = find_fingertips(seg, kPalm, p);
  EXPECT_EQ(tips_near(split, along(-94, 82), 5), 1);
  EXPECT_EQ(tips_near(split, along(-86, 82), 5), 1);
  p.split_dip_factor = 0;  // the thesis' rule alone merges them
  const auto merged = find_fingertips(seg, kPalm, p);
  EXPECT_EQ(tips_near(merged, along(-90, 82), 8), 1);
  EXPECT_EQ(merged.size(), split.size() - 1);
  // One rounded tip: its hull points are never split (the arc between them is straight).
  Scene one;
  one.finger(-90, 80, 14);
  EXPECT_EQ(find_fingertips(one.segment(), kPalm, FingertipsParams{}).size(), 1u);
}

TEST(LackFingertipsReal, AnEndWiderThanAFingerIsNoTip) {
  Scene s;
  s.finger(-90, 85);
  // A 40 px wide end (1.3 palm radii) reaching 90 px down, ending on no readings.
  cv::line(s.depth, along(90, 25), along(90, 90), cv::Scalar(600), 40);
  const HandSegment seg = s.segment();
  FingertipsParams p;
  EXPECT_NEAR(width_behind(seg.mask, along(90, 110), kPalm, 0.5), 40, 2);
  const auto tips = find_fingertips(seg, kPalm, p);
  EXPECT_EQ(tips_near(tips, along(-90, 85), 8), 1);
  EXPECT_EQ(tips_near(tips, along(90, 110), 30), 0);
  p.max_width_factor = 0;
  EXPECT_GE(tips_near(find_fingertips(seg, kPalm, p), along(90, 110), 30), 1);
  // width_behind is 0 off the mask.
  EXPECT_EQ(width_behind(seg.mask, cv::Point2f(5, 5), kPalm, 0.5), 0);
}

TEST(LackFingertipsReal, AShortThumbNearThePalmIsNotJudgedByThePalmsWidth) {
  // A bent thumb on the real SR305 frames: its tip 1.15-1.45 palm radii from the centre. Half a
  // radius behind it the probe lands on the palm disc (66 px wide), which says nothing about the
  // thumb: with a min_tip_factor that admits it, the width test must not drop it.
  Scene s;
  s.finger(-90, 85);
  s.finger(0, 34, 12);  // the round end reaches 40 px: 1.33 radii
  const HandSegment seg = s.segment();
  EXPECT_EQ(width_behind(seg.mask, along(0, 40), kPalm, 0.5), 0);
  FingertipsParams p;
  p.min_tip_factor = 1.1;
  const auto tips = find_fingertips(seg, kPalm, p);
  EXPECT_EQ(tips_near(tips, along(0, 40), 5), 1);
  EXPECT_EQ(tips_near(tips, along(-90, 85), 8), 1);
  // Further out the probe is off the palm and the width is the finger's.
  EXPECT_NEAR(width_behind(seg.mask, along(-90, 85), kPalm, 0.5), 10, 2);
}

}  // namespace
}  // namespace hf::lack
