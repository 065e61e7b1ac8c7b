#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "core/node_runner.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf {
namespace {

HandFeatures3D points_at(cv::Point3d palm) {
  HandFeatures3D p;
  p.palm = palm;
  p.middle = palm + cv::Point3d(0, -90, 5);
  p.thumb = palm + cv::Point3d(60, -20, 0);
  p.disparity_palm = 100;
  return p;
}

// Still hand with noise: the filtered points scatter much less than the measured ones, around the
// same place, and the disparities pass through.
TEST(PointsFilter, SteadiesAStillHandAroundItsPlace) {
  NodeRunner r("type: points_filter\nparams: { min_cutoff: 1.0, beta: 0.05 }");
  cv::RNG rng(4);
  const cv::Point3d where(10, 20, 350);
  double in_var = 0, out_var = 0;
  cv::Point3d mean_out(0, 0, 0);
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const cv::Point3d noise(rng.gaussian(2), rng.gaussian(2), rng.gaussian(2));
    r.set_media_time(i / 30.0);
    r.set("points", points_at(where + noise));
    r.step();
    const auto* out = r.get<HandFeatures3D>("points");
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(out->disparity_palm, 100);
    if (i < 30) continue;  // settling
    const cv::Point3d e = out->palm - where;
    in_var += noise.dot(noise);
    out_var += e.dot(e);
    mean_out += out->palm * (1.0 / (n - 30));
    EXPECT_NEAR(cv::norm(out->middle - out->palm), cv::norm(cv::Point3d(0, -90, 5)), 6.0);
  }
  EXPECT_LT(out_var, 0.25 * in_var);
  EXPECT_LT(cv::norm(mean_out - where), 0.5);
}

// A hand moving at 300 mm/s: the filter follows with little lag (the cutoff rises with speed);
// bypass passes every point unchanged; a gap restarts the filter at the new measurement.
TEST(PointsFilter, FollowsMotionBypassesAndRestartsAfterAGap) {
  NodeRunner r("type: points_filter\nparams: { min_cutoff: 1.0, beta: 0.05, max_gap_s: 0.2 }");
  NodeRunner off("type: points_filter\nparams: { bypass: true }");
  cv::Point3d last;
  for (int i = 0; i < 60; ++i) {
    const cv::Point3d p(300.0 * i / 30.0, 0, 350);
    r.set_media_time(i / 30.0);
    r.set("points", points_at(p));
    r.step();
    off.set_media_time(i / 30.0);
    off.set("points", points_at(p));
    off.step();
    EXPECT_EQ(off.get<HandFeatures3D>("points")->palm, p);
    last = r.get<HandFeatures3D>("points")->palm;
    if (i > 20) {
      EXPECT_LT(p.x - last.x, 15.0) << "frame " << i;  // lag below 15 mm
    }
    EXPECT_LE(last.x, p.x + 1e-9);
  }
  r.set_media_time(60 / 30.0 + 0.5);  // 0.5 s without a hand
  r.set("points", points_at({-100, 50, 400}));
  r.step();
  EXPECT_EQ(r.get<HandFeatures3D>("points")->palm, cv::Point3d(-100, 50, 400));
  r.set_media_time(60 / 30.0 + 0.6);
  r.step();  // no points: nothing
  EXPECT_TRUE(r.output("points").empty());
  // A non-finite point passes unfiltered and restarts the filters at the next measurement.
  r.set_media_time(60 / 30.0 + 0.63);
  r.set("points", points_at({std::nan(""), 0, 400}));
  r.step();
  EXPECT_TRUE(std::isnan(r.get<HandFeatures3D>("points")->palm.x));
  r.set_media_time(60 / 30.0 + 0.67);
  r.set("points", points_at({7, 8, 390}));
  r.step();
  EXPECT_EQ(r.get<HandFeatures3D>("points")->palm, cv::Point3d(7, 8, 390));
}

}  // namespace
}  // namespace hf
