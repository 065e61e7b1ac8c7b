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

// The JSON a truth line holds, field by field, against literal text: a field dropped or renamed
// by to_json (or read back wrongly by from_json) fails here, which a round trip cannot see.
GroundTruth hand_made_truth() {
  GroundTruth g;
  g.frame = 7;
  g.time_s = 0.25;
  g.sensor = "stereo";
  g.sequence = "palm_pose";
  g.repetition = 2;
  g.hand_present = true;
  g.stereo = true;
  g.palm_center3d = {1, 2, 300};
  g.palm_center_model = {1, 2, 310};
  g.palm_center2d = {320, 240};
  g.palm_center2d_right = {300, 240};
  for (int f = 0; f < kFingers; ++f) {
    FingerTruth& t = g.fingers[f];
    t.visible = f != 2;
    t.visible_pixels = 100 * f;
    for (int k = 0; k < 4; ++k) {
      t.joints3d[k] = cv::Point3d(f, k, 400);
      t.joints2d[k] = cv::Point2d(10 * f, k);
      t.joints2d_right[k] = cv::Point2d(10 * f - 5, k);
    }
    g.angles.finger[f] = {static_cast<double>(f), 10.0 + f, 20.0 + f, 30.0 + f};
  }
  g.scripted_visible = 0x1b;  // all but the middle finger
  g.pose.t = {5, 6, 700};
  g.hand_scale = 1.5;
  g.holding = true;
  g.hand_pixels = 4321;
  return g;
}

TEST(GroundTruth, JsonFieldsAreTheDocumentedOnes) {
  const std::string want =
      R"({"angles":{"index":{"abduction":1.0,"base":11.0,"middle":21.0,"top":31.0},)"
      R"("little":{"abduction":4.0,"base":14.0,"middle":24.0,"top":34.0},)"
      R"("middle":{"abduction":2.0,"base":12.0,"middle":22.0,"top":32.0},)"
      R"("ring":{"abduction":3.0,"base":13.0,"middle":23.0,"top":33.0},)"
      R"("thumb":{"abduction":0.0,"base":10.0,"middle":20.0,"top":30.0}},)"
      R"("fingers":{"index":{"joints2d":{"base":[10.0,0.0],"middle":[10.0,1.0],"tip":[10.0,3.0],)"
      R"("top":[10.0,2.0]},"joints2d_right":{"base":[5.0,0.0],"middle":[5.0,1.0],"tip":[5.0,3.0],)"
      R"("top":[5.0,2.0]},"joints3d":{"base":[1.0,0.0,400.0],"middle":[1.0,1.0,400.0],)"
      R"("tip":[1.0,3.0,400.0],"top":[1.0,2.0,400.0]},"scripted_visible":true,"visible":true,)"
      R"("visible_pixels":100},)"
      R"("little":{"joints2d":{"base":[40.0,0.0],"middle":[40.0,1.0],"tip":[40.0,3.0],)"
      R"("top":[40.0,2.0]},"joints2d_right":{"base":[35.0,0.0],"middle":[35.0,1.0],)"
      R"("tip":[35.0,3.0],"top":[35.0,2.0]},"joints3d":{"base":[4.0,0.0,400.0],)"
      R"("middle":[4.0,1.0,400.0],"tip":[4.0,3.0,400.0],"top":[4.0,2.0,400.0]},)"
      R"("scripted_visible":true,"visible":true,"visible_pixels":400},)"
      R"("middle":{"joints2d":{"base":[20.0,0.0],"middle":[20.0,1.0],"tip":[20.0,3.0],)"
      R"("top":[20.0,2.0]},"joints2d_right":{"base":[15.0,0.0],"middle":[15.0,1.0],)"
      R"("tip":[15.0,3.0],"top":[15.0,2.0]},"joints3d":{"base":[2.0,0.0,400.0],)"
      R"("middle":[2.0,1.0,400.0],"tip":[2.0,3.0,400.0],"top":[2.0,2.0,400.0]},)"
      R"("scripted_visible":false,"visible":false,"visible_pixels":200},)"
      R"("ring":{"joints2d":{"base":[30.0,0.0],"middle":[30.0,1.0],"tip":[30.0,3.0],)"
      R"("top":[30.0,2.0]},"joints2d_right":{"base":[25.0,0.0],"middle":[25.0,1.0],)"
      R"("tip":[25.0,3.0],"top":[25.0,2.0]},"joints3d":{"base":[3.0,0.0,400.0],)"
      R"("middle":[3.0,1.0,400.0],"tip":[3.0,3.0,400.0],"top":[3.0,2.0,400.0]},)"
      R"("scripted_visible":true,"visible":true,"visible_pixels":300},)"
      R"("thumb":{"joints2d":{"base":[0.0,0.0],"middle":[0.0,1.0],"tip":[0.0,3.0]},)"
      R"("joints2d_right":{"base":[-5.0,0.0],"middle":[-5.0,1.0],"tip":[-5.0,3.0]},)"
      R"("joints3d":{"base":[0.0,0.0,400.0],"middle":[0.0,1.0,400.0],"tip":[0.0,3.0,400.0]},)"
      R"("scripted_visible":true,"visible":true,"visible_pixels":0}},)"
      R"("frame":7,"hand_pixels":4321,"hand_present":true,"hand_scale":1.5,"holding":true,)"
      R"("palm_center2d":[320.0,240.0],"palm_center2d_right":[300.0,240.0],)"
      R"("palm_center3d":[1.0,2.0,300.0],"palm_center_model":[1.0,2.0,310.0],)"
      R"("pose":{"R":[[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]],"t":[5.0,6.0,700.0]},)"
      R"("repetition":2,"sensor":"stereo","sequence":"palm_pose","time_s":0.25})";
  const GroundTruth g = hand_made_truth();
  EXPECT_EQ(nlohmann::json(g).dump(), want);
  // Read back from the literal text: every field lands where it came from.
  const GroundTruth h = nlohmann::json::parse(want).get<GroundTruth>();
  EXPECT_EQ(h.frame, 7);
  EXPECT_EQ(h.time_s, 0.25);
  EXPECT_EQ(h.sensor, "stereo");
  EXPECT_EQ(h.sequence, "palm_pose");
  EXPECT_EQ(h.repetition, 2);
  EXPECT_TRUE(h.hand_present);
  EXPECT_TRUE(h.stereo);
  EXPECT_FALSE(h.egocentric);
  EXPECT_EQ(h.palm_center3d, cv::Point3d(1, 2, 300));
  EXPECT_EQ(h.palm_center_model, cv::Point3d(1, 2, 310));
  EXPECT_EQ(h.palm_center2d, cv::Point2d(320, 240));
  EXPECT_EQ(h.palm_center2d_right, cv::Point2d(300, 240));
  EXPECT_EQ(h.scripted_visible, 0x1bu);
  for (int f = 0; f < kFingers; ++f) {
    EXPECT_EQ(h.fingers[f].visible, f != 2) << f;
    EXPECT_EQ(h.fingers[f].visible_pixels, 100 * f) << f;
    for (int k = 0; k < 4; ++k) {
      // The thumb has no top joint: reading back repeats its middle (IP) joint there.
      const int src = f == 0 && k == 2 ? 1 : k;
      EXPECT_EQ(h.fingers[f].joints3d[k], cv::Point3d(f, src, 400)) << f << " " << k;
      EXPECT_EQ(h.fingers[f].joints2d[k], cv::Point2d(10 * f, src)) << f << " " << k;
      EXPECT_EQ(h.fingers[f].joints2d_right[k], cv::Point2d(10 * f - 5, src)) << f << " " << k;
    }
    EXPECT_EQ(h.angles.finger[f].abduction, f);
    EXPECT_EQ(h.angles.finger[f].top, 30.0 + f);
  }
  EXPECT_EQ(h.pose.t, cv::Vec3d(5, 6, 700));
  EXPECT_EQ(h.hand_scale, 1.5);
  EXPECT_TRUE(h.holding);
  EXPECT_EQ(h.hand_pixels, 4321);
}

// Egocentric frames add the screen and the gesture; a frame without a hand stops after them.
TEST(GroundTruth, EgocentricJsonWithoutAHand) {
  GroundTruth g;
  g.frame = 3;
  g.sensor = "egocentric";
  g.sequence = "hover";
  g.egocentric = true;
  for (int i = 0; i < 4; ++i) {
    g.screen_corners[i] = {100.0 + i, 50.0};
    g.bezel_corners[i] = {90.0 + i, 40.0};
  }
  g.screen_visible = false;
  g.display = "tv";
  g.gesture = "swipe_left";
  g.gesture_index = 4;
  const std::string want =
      R"({"bezel_corners":[[90.0,40.0],[91.0,40.0],[92.0,40.0],[93.0,40.0]],"display":"tv",)"
      R"("frame":3,"gesture":"swipe_left","gesture_index":4,"hand_present":false,"repetition":0,)"
      R"("screen_corners":[[100.0,50.0],[101.0,50.0],[102.0,50.0],[103.0,50.0]],)"
      R"("screen_visible":false,"sensor":"egocentric","sequence":"hover","time_s":0.0})";
  EXPECT_EQ(nlohmann::json(g).dump(), want);
  const GroundTruth h = nlohmann::json::parse(want).get<GroundTruth>();
  EXPECT_TRUE(h.egocentric);
  EXPECT_FALSE(h.hand_present);
  EXPECT_FALSE(h.screen_visible);
  EXPECT_EQ(h.display, "tv");
  EXPECT_EQ(h.gesture, "swipe_left");
  EXPECT_EQ(h.gesture_index, 4);
  EXPECT_EQ(h.screen_corners[3], cv::Point2d(103, 50));
  EXPECT_EQ(h.bezel_corners[0], cv::Point2d(90, 40));
  // Lines rendered before display styles: no screen_visible/display, read as a lit laptop.
  const GroundTruth old =
      nlohmann::json::parse(R"({"frame":1,"screen_corners":[[0,0],[1,0],[1,1],[0,1]],)"
                            R"("bezel_corners":[[0,0],[1,0],[1,1],[0,1]]})")
          .get<GroundTruth>();
  EXPECT_TRUE(old.screen_visible);
  EXPECT_EQ(old.display, "laptop");
  EXPECT_EQ(old.gesture, "none");
}

}  // namespace
}  // namespace hf::synth
