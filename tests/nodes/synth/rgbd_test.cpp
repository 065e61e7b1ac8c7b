#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/sensors.hpp"

namespace hf::synth {
namespace {

// True when the silhouette has a pixel within `radius` of `p`.
bool near_silhouette(const cv::Mat& mask, cv::Point2d p, int radius) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int u = cvRound(p.x) + dx, v = cvRound(p.y) + dy;
      if (u >= 0 && v >= 0 && u < mask.cols && v < mask.rows && mask.at<uint8_t>(v, u)) return true;
    }
  return false;
}

TEST(SyntheticRgbd, OutputsHaveTheDocumentedFormats) {
  NodeRunner r("type: synthetic_rgbd\nparams: { sequence: palm_pose, frames: 2 }");
  ASSERT_TRUE(r.step());
  const cv::Mat& color = r.output("color").get<cv::Mat>();
  const cv::Mat& depth = r.output("depth").get<cv::Mat>();
  EXPECT_EQ(color.type(), CV_8UC3);
  EXPECT_EQ(color.size(), cv::Size(640, 480));
  EXPECT_EQ(depth.type(), CV_16UC1);
  EXPECT_EQ(r.output("mask").get<cv::Mat>().type(), CV_8UC1);
  const auto& g = r.output("truth").get<GroundTruth>();
  EXPECT_TRUE(g.hand_present);
  const nlohmann::json j = r.output("truth").to_json();
  EXPECT_TRUE(j["value"].contains("fingers"));
  EXPECT_TRUE(j["value"]["fingers"]["index"]["joints3d"].contains("tip"));
  ASSERT_TRUE(r.step());
  EXPECT_FALSE(r.step());  // frames: 2
}

// A projected ground-truth fingertip of a visible finger lies on the rendered silhouette (the tip
// is the extreme surface point, so within 1 px of the outline), on every 10th frame of the
// sequences with a hand.
TEST(SyntheticRgbd, FingertipsLieOnTheSilhouette) {
  for (const char* seq : {"palm_pose", "occlusion_1", "lateral_bend", "swipe_up"}) {
    RgbdConfig c;
    c.sequence = seq;
    const RgbdSensor s(c);
    int checked = 0;
    for (int64_t n = 0; n < s.frames(); n += 10) {
      const SensorFrame f = s.render(n);
      for (int k = 0; k < kFingers; ++k) {
        const FingerTruth& ft = f.truth.fingers[k];
        if (!ft.visible || ft.visible_pixels < 60) continue;
        EXPECT_TRUE(near_silhouette(f.mask, ft.joints2d[3], 1))
            << seq << " frame " << n << " finger " << k << " tip " << ft.joints2d[3];
        ++checked;
      }
    }
    EXPECT_GT(checked, 5) << seq;
  }
}

// The depth at the palm centre equals its ground-truth z within the noise: sigma is 1.5 mm at
// 0.8 m (Kinect v1 model), the quantisation step 2 mm; allow 3 sigma + one step.
TEST(SyntheticRgbd, DepthAtPalmCentreMatchesTruth) {
  for (const char* seq : {"palm_pose", "occlusion_3"}) {
    RgbdConfig c;
    c.sequence = seq;
    const RgbdSensor s(c);
    int checked = 0;
    for (int64_t n = 0; n < s.frames(); n += 7) {
      const SensorFrame f = s.render(n);
      const GroundTruth& g = f.truth;
      const int u = cvRound(g.palm_center2d.x), v = cvRound(g.palm_center2d.y);
      const uint16_t d = f.depth.at<uint16_t>(v, u);
      if (d == 0) continue;  // a dropout: the sensor gave no reading there
      const double zm = g.palm_center3d.z / 1000 - 0.4;
      const double sigma = 1000 * (0.0012 + 0.0019 * zm * zm);
      const double step = g.palm_center3d.z * g.palm_center3d.z / (8 * 525.0 * 75.0);
      EXPECT_NEAR(d, g.palm_center3d.z, 3 * sigma + step + 0.5) << seq << " frame " << n;
      ++checked;
    }
    EXPECT_GT(checked, 15) << seq;
  }
}

// Hidden fingers really are hidden: while an occlusion state is held, every finger the script
// hides covers no pixel at all, and every finger it shows is visible.
TEST(SyntheticRgbd, HiddenFingersHaveNoSilhouettePixels) {
  for (const char* seq : {"occlusion_1", "occlusion_2", "occlusion_3", "occlusion_4"}) {
    RgbdConfig c;
    c.sequence = seq;
    c.repeat = 2;
    c.seed = 7;
    const RgbdSensor s(c);
    int hidden_checked = 0;
    for (int64_t n = 0; n < s.frames(); n += 3) {
      const SensorFrame f = s.render(n);
      if (!f.truth.holding) continue;
      for (int k = 0; k < kFingers; ++k) {
        const bool scripted = (f.truth.scripted_visible >> k) & 1u;
        if (scripted) {
          EXPECT_TRUE(f.truth.fingers[k].visible) << seq << " frame " << n << " finger " << k;
        } else {
          EXPECT_EQ(f.truth.fingers[k].visible_pixels, 0)
              << seq << " frame " << n << " finger " << k;
          ++hidden_checked;
        }
      }
    }
    EXPECT_GT(hidden_checked, 50) << seq;
  }
}

TEST(SyntheticRgbd, DepthHasHolesAtOccludingEdges) {
  RgbdConfig c;
  c.sequence = "occlusion_1";
  const RgbdSensor s(c);
  const SensorFrame f = s.render(10);
  cv::Mat edge, dil, holes;
  cv::morphologyEx(f.mask, edge, cv::MORPH_GRADIENT, cv::Mat());
  cv::dilate(edge, dil, cv::Mat());
  holes = (f.depth == 0) & dil;
  const double share = cv::countNonZero(holes) / std::max(1.0, double(cv::countNonZero(dil)));
  EXPECT_GT(share, 0.2);  // a good part of the hand outline has no reading
  EXPECT_LT(cv::countNonZero((f.depth == 0) & f.mask), 0.15 * cv::countNonZero(f.mask));
}

TEST(SyntheticRgbd, SameSeedGivesIdenticalFrames) {
  const std::string yaml = "type: synthetic_rgbd\nparams: { sequence: occlusion_2, seed: 5 }";
  NodeRunner a(yaml), b(yaml),
      c("type: synthetic_rgbd\nparams: { sequence: occlusion_2, seed: 6 }");
  for (int i = 0; i < 40; ++i) {
    a.step();
    b.step();
    c.step();
  }
  for (const char* port : {"color", "depth", "mask"}) {
    const cv::Mat& x = a.output(port).get<cv::Mat>();
    const cv::Mat& y = b.output(port).get<cv::Mat>();
    EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0) << port;
  }
  EXPECT_GT(
      cv::norm(a.output("color").get<cv::Mat>(), c.output("color").get<cv::Mat>(), cv::NORM_L1), 0);
  EXPECT_EQ(nlohmann::json(a.output("truth").get<GroundTruth>()),
            nlohmann::json(b.output("truth").get<GroundTruth>()));
}

TEST(SyntheticRgbd, NoHandMeansNoHand) {
  NodeRunner r("type: synthetic_rgbd\nparams: { sequence: distractors, frames: 3 }");
  r.step();
  EXPECT_FALSE(r.output("truth").get<GroundTruth>().hand_present);
  EXPECT_EQ(cv::countNonZero(r.output("mask").get<cv::Mat>()), 0);
}

TEST(GroundTruth, JsonRoundTrip) {
  RgbdConfig c;
  c.sequence = "occlusion_4";
  const RgbdSensor s(c);
  const GroundTruth g = s.render(60).truth;
  const GroundTruth h = nlohmann::json(g).get<GroundTruth>();
  EXPECT_EQ(nlohmann::json(g), nlohmann::json(h));
}

}  // namespace
}  // namespace hf::synth
