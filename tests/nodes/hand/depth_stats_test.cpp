// nodes/eval/depth_stats.hpp on a constructed depth map with known holes, noise and mixed pixels.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "nodes/eval/depth_stats.hpp"

namespace hf::eval {
namespace {

TEST(DepthStats, MeasuresKnownHolesNoiseFlyingPixelsAndSteps) {
  const cv::Point c(150, 150);
  cv::Mat noise(300, 300, CV_32F);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2.0);
  cv::Mat d(300, 300, CV_16UC1, cv::Scalar(800));  // the background 200 mm behind
  cv::Mat disc(300, 300, CV_8U, cv::Scalar(0));
  cv::circle(disc, c, 50, cv::Scalar(255), cv::FILLED);
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x)
      if (disc.at<uint8_t>(y, x))
        d.at<uint16_t>(y, x) = cv::saturate_cast<uint16_t>(600 + noise.at<float>(y, x));
  cv::Mat inner, ring;
  cv::erode(disc, inner, cv::Mat(), cv::Point(-1, -1), 2);
  cv::dilate(disc, ring, cv::Mat(), cv::Point(-1, -1), 3);
  ring &= ~disc;
  // Every 10th pixel of the inner rim and every 50th inside lose their reading; every 8th of the
  // ring outside reads 700 (between hand and background).
  int k = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x) {
      if (disc.at<uint8_t>(y, x) && !inner.at<uint8_t>(y, x) && k++ % 10 == 0)
        d.at<uint16_t>(y, x) = 0;
      if (inner.at<uint8_t>(y, x) && (x * 7 + y * 13) % 50 == 0) d.at<uint16_t>(y, x) = 0;
      if (ring.at<uint8_t>(y, x) && (x + 3 * y) % 8 == 0) d.at<uint16_t>(y, x) = 700;
    }
  const lack::PalmCircle palm{cv::Point2f(c), 40, 600};
  const auto st = measure_hand_depth(d, palm);
  ASSERT_TRUE(st.has_value());
  EXPECT_NEAR(st->rim_holes, 0.10, 0.03);
  EXPECT_NEAR(st->inner_holes, 0.02, 0.006);
  EXPECT_NEAR(st->palm_noise_mm, 2.0, 0.3);  // sigma 2 mm, rounded to whole mm
  EXPECT_NEAR(st->flying, 0.125, 0.03);
  EXPECT_NEAR(st->step_mm, 1.0, 0.05);
  // Readings in 2 mm steps: the step is 2.
  cv::Mat coarse = d.clone();
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x) coarse.at<uint16_t>(y, x) &= ~1u;
  EXPECT_NEAR(measure_hand_depth(coarse, palm)->step_mm, 2.0, 0.1);
  // No palm depth, or a palm on no hand: nothing to measure.
  EXPECT_FALSE(measure_hand_depth(d, lack::PalmCircle{cv::Point2f(c), 40, 0}).has_value());
  EXPECT_FALSE(measure_hand_depth(cv::Mat(300, 300, CV_16UC1, cv::Scalar(0)), palm).has_value());
  EXPECT_NEAR(median_stats({*st, *st}).palm_noise_mm, st->palm_noise_mm, 1e-9);
  // Every ring pixel beside the background has its reading but the few rim pixels without one
  // that the closing does not take back into the silhouette.
  EXPECT_LT(st->edge_gap, 0.03);
}

TEST(DepthStats, JudgesFlyingPixelsAgainstTheBackgroundBesideThemAndCountsTheEdgeGap) {
  // A hand (disc at 600 mm) before a background that is no plane: 800 mm left of x = 150, 1400
  // right of it; beside the hand below y = 175 nothing is in range (a third of the ring). Every 4th
  // pixel of the rest of the 3 px ring outside the hand has no reading.
  const cv::Point c(150, 150);
  cv::Mat d(300, 300, CV_16UC1, cv::Scalar(1400));
  d.colRange(0, 150).setTo(800);
  d.rowRange(175, 300).setTo(0);
  cv::Mat disc(300, 300, CV_8U, cv::Scalar(0));
  cv::circle(disc, c, 50, cv::Scalar(255), cv::FILLED);
  d.setTo(600, disc);
  cv::Mat ring;
  cv::dilate(disc, ring, cv::Mat(), cv::Point(-1, -1), 3);
  ring &= ~disc;
  int k = 0, judged = 0, gaps = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x)
      if (ring.at<uint8_t>(y, x) && y < 175) {
        ++judged;
        if (k++ % 4 == 0) d.at<uint16_t>(y, x) = 0, ++gaps;
      }
  const auto st = measure_hand_depth(d, lack::PalmCircle{cv::Point2f(c), 40, 600});
  ASSERT_TRUE(st.has_value());
  // The 800 mm readings continue the background beside them: no mixed readings but a few where the
  // background's own step lies within 6 px (against the median of the whole background, 1400,
  // every 800 mm reading of the ring would be one: about 0.3).
  EXPECT_LT(st->flying, 0.01);
  // A quarter where the background is in range (the ring pixels just below y = 175 see some of
  // it within 6 px: a little more); counting the out-of-range third would give a half.
  EXPECT_NEAR(st->edge_gap, static_cast<double>(gaps) / judged, 0.06);
}

}  // namespace
}  // namespace hf::eval
