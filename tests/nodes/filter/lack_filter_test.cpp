#include <gtest/gtest.h>

#include "core/node_runner.hpp"
#include "nodes/filter/lack_kalman.hpp"

namespace hf::lack {
namespace {

TEST(LackKalman, TransitionIsTheThesisA) {
  Eigen::Matrix4d a;
  a << 1, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_EQ(PointKalman::transition(), a);
}

// One predict/correct step worked out by hand for P0 = I, Q = q I, R = r I, x0 = (10, 20, 0, 0):
// P- = A A^T + q I has the x block [[2 + q, 1], [1, 1 + q]] (same for y), so with S = 2 + q + r
// the gain is K_x = (2 + q) / S, K_vx = 1 / S, and a measurement (12, 21) gives
// x = 10 + 2 K_x, vx = 2 K_vx, y = 20 + K_x, vy = K_vx; P_xx = (2 + q) r / S.
TEST(LackKalman, OneStepMatchesTheHandComputation) {
  for (const auto& [q, r] : {std::pair{1e-4, 1e-4}, std::pair{1e-2, 1e-1}}) {
    PointKalman k(q, r, 1.0);
    k.init({10, 20});
    const Eigen::Vector2d out = k.step({12, 21});
    const double s = 2 + q + r, kx = (2 + q) / s, kv = 1 / s;
    EXPECT_NEAR(k.state()(0), 10 + 2 * kx, 1e-12);
    EXPECT_NEAR(k.state()(1), 20 + kx, 1e-12);
    EXPECT_NEAR(k.state()(2), 2 * kv, 1e-12);
    EXPECT_NEAR(k.state()(3), kv, 1e-12);
    EXPECT_NEAR(out.x(), k.state()(0), 1e-12);
    EXPECT_NEAR(k.covariance()(0, 0), (2 + q) * r / s, 1e-12);
    // P(vx, vx) = (1 + q) - 1 / S.
    EXPECT_NEAR(k.covariance()(2, 2), 1 + q - 1 / s, 1e-12);
  }
}

TEST(LackKalman, FollowsAConstantVelocityAndSmoothsNoise) {
  PointKalman k(1e-2, 1e-1, 1.0);
  cv::RNG rng(3);
  const double sigma = std::sqrt(1e-1);  // the noise R describes
  double err_raw = 0, err_filt = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d truth(2.0 * i, 100 - 1.0 * i);
    const Eigen::Vector2d z = truth + Eigen::Vector2d(rng.gaussian(sigma), rng.gaussian(sigma));
    const Eigen::Vector2d f = k.step(z);
    if (i >= 50) err_raw += (z - truth).norm(), err_filt += (f - truth).norm();
  }
  EXPECT_LT(err_filt, 0.8 * err_raw) << err_filt << " vs " << err_raw;
  EXPECT_NEAR(k.state()(2), 2.0, 0.2);
  EXPECT_NEAR(k.state()(3), -1.0, 0.2);
}

NumberedFingers hand(cv::Point2f palm) {
  NumberedFingers f;
  f.initialised = true;
  f.palm = {palm, 30, 700};
  f.finger[1].visible = true;
  f.finger[1].joint = palm + cv::Point2f(0, -30);
  f.finger[1].tip = palm + cv::Point2f(0, -80);
  return f;
}

TEST(LackKalman, NodeSmoothsResetsOnUndefinedStatusAndPassesTips) {
  NodeRunner r("type: lack_kalman");
  r.set("fingers", hand({100, 100}));
  r.step();
  EXPECT_EQ(r.output("palm").get<PalmCircle>().center, cv::Point2f(100, 100));
  r.set("fingers", hand({104, 100}));
  r.step();
  const NumberedFingers& f = r.output("fingers").get<NumberedFingers>();
  EXPECT_GT(f.palm.center.x, 100);
  EXPECT_LT(f.palm.center.x, 104.001);
  EXPECT_EQ(f.finger[1].tip, cv::Point2f(104, 20)) << "tips are not filtered";
  EXPECT_FALSE(f.finger[2].visible);
  r.set("fingers", hand({-5, 100}));  // palm outside the image: reinitialise
  r.step();
  EXPECT_TRUE(r.output("palm").empty());
  r.set("fingers", hand({300, 200}));
  r.step();
  EXPECT_EQ(r.output("palm").get<PalmCircle>().center, cv::Point2f(300, 200)) << "fresh filter";
  r.step();
  EXPECT_TRUE(r.output("fingers").empty());
}

}  // namespace
}  // namespace hf::lack
