// nodes/synth/sr305_depth.hpp on a constructed scene: a disc (the hand) 600 mm away in front of a
// wall at 1000 mm, and beyond x = 200 a wall at 2000 mm, past the SR305's 1.5 m.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "nodes/synth/sr305_depth.hpp"

namespace hf::synth {
namespace {

constexpr int kW = 240, kH = 200;
const cv::Point kCentre(100, 100);
constexpr int kRadius = 40;

Buffers scene() {
  Buffers b;
  b.depth = cv::Mat(kH, kW, CV_32F, cv::Scalar(1000));
  b.depth.colRange(200, kW).setTo(2000);
  cv::circle(b.depth, kCentre, kRadius, cv::Scalar(600), cv::FILLED);
  return b;
}

// Readings and pixels at a distance from the disc's edge in [from, to) px, left of x = 160 (away
// from the projector's shadow side and the far wall).
std::pair<int, int> readings_at(const cv::Mat& d, double from, double to) {
  int with = 0, all = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < 160; ++x) {
      const double r = cv::norm(cv::Point(x, y) - kCentre) - kRadius;
      if (r < from || r >= to) continue;
      ++all;
      with += d.at<uint16_t>(y, x) != 0;
    }
  return {with, all};
}

TEST(Sr305Depth, EmptiesTheFarSideOfAnEdgeAndStopsAtItsRange) {
  const Buffers b = scene();
  DepthModel range;
  range.focal_px = 476;
  range.projector_baseline_mm = 0;  // no shadow: the filter's band alone
  const NoiseTable noise(cv::Size(kW, kH), 0, 11);
  Sr305Model m;
  m.hole_rate = 0;
  m.edge_drop = 0;
  const cv::Mat d = sr305_depth(b, range, m, noise, 5);
  ASSERT_EQ(d.type(), CV_16UC1);
  // The far side within far_edge_px (3) of the disc: far_drop (0.7) of the readings missing.
  const auto [band_with, band_all] = readings_at(d, 0.5, 2.5);
  ASSERT_GT(band_all, 100);
  EXPECT_NEAR(1.0 - static_cast<double>(band_with) / band_all, m.far_drop, 0.1);
  // Further out, and on the disc itself, every reading is there.
  const auto [out_with, out_all] = readings_at(d, 5, 20);
  EXPECT_EQ(out_with, out_all);
  const auto [in_with, in_all] = readings_at(d, -30, -1);
  EXPECT_EQ(in_with, in_all);
  // The wall at 2 m is beyond the SR305's range: no reading; the 1 m wall reads 1000.
  EXPECT_EQ(cv::countNonZero(d.colRange(205, kW)), 0);
  EXPECT_NEAR(d.at<uint16_t>(10, 150), 1000, 10);
  // Without the filter (far_drop 0) the band keeps its readings.
  Sr305Model open = m;
  open.far_drop = 0;
  const cv::Mat unfiltered = sr305_depth(b, range, open, noise, 5);
  const auto [kept, kept_all] = readings_at(unfiltered, 0.5, 2.5);
  EXPECT_EQ(kept, kept_all);
}

}  // namespace
}  // namespace hf::synth
