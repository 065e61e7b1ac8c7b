#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/sensors.hpp"

namespace hf::synth {
namespace {

double grey_at(const cv::Mat& bgr, cv::Point2d p) {
  const cv::Vec3b c = bgr.at<cv::Vec3b>(cvRound(p.y), cvRound(p.x));
  return (c[0] + c[1] + c[2]) / 3.0;
}

// The ground-truth display corners sit where the image turns from the bright display to the dark
// bezel: 6 px inside (towards the display centre) it is bright, halfway to the bezel corner dark.
TEST(SyntheticEgocentric, ScreenCornersAreWhereTheImageSaysSo) {
  EgocentricConfig c;
  c.sequence = "hover";
  c.motion_blur = 0;
  const EgocentricSensor s(c);
  for (int64_t n : {0, 30, 60}) {
    const SensorFrame f = s.render(n);
    const auto& sc = f.truth.screen_corners;
    const cv::Point2d centre = (sc[0] + sc[1] + sc[2] + sc[3]) * 0.25;
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d in = sc[i] + (centre - sc[i]) * (8.0 / cv::norm(centre - sc[i]));
      const cv::Point2d bezel = (sc[i] + f.truth.bezel_corners[i]) * 0.5;
      EXPECT_GT(grey_at(f.color, in), 120) << "frame " << n << " corner " << i;
      EXPECT_LT(grey_at(f.color, bezel), 90) << "frame " << n << " corner " << i;
    }
  }
}

struct Track {
  std::vector<cv::Point2d> tip;
  std::vector<std::string> label;
};

Track track(const std::string& seq, int repeat) {
  EgocentricConfig c;
  c.sequence = seq;
  c.repeat = repeat;
  const EgocentricSensor s(c);
  Track t;
  for (int64_t n = 0; n < s.frames(); ++n) {
    const SensorFrame f = s.render(n);
    t.tip.push_back(f.truth.fingers[1].joints2d[3]);
    t.label.push_back(f.truth.gesture);
  }
  return t;
}

// A swipe moves the index fingertip fast enough for the documented detector (more than 35 px
// between frames, in the swipe's direction); hovering and wandering never do.
TEST(SyntheticEgocentric, SwipesAreFastAndOtherMotionIsNot) {
  const Track left = track("swipe_left", 2);
  double fastest = 0;
  int swipe_frames = 0;
  for (size_t i = 1; i < left.tip.size(); ++i) {
    if (left.label[i] != "swipe_left") continue;
    ++swipe_frames;
    fastest = std::max(fastest, left.tip[i - 1].x - left.tip[i].x);
  }
  EXPECT_GT(swipe_frames, 6);
  EXPECT_GT(fastest, 35);
  for (const char* seq : {"hover", "wander"}) {
    const Track t = track(seq, 1);
    double max_step = 0;
    for (size_t i = 1; i < t.tip.size(); ++i) {
      max_step = std::max(max_step, cv::norm(t.tip[i] - t.tip[i - 1]));
      EXPECT_EQ(t.label[i].rfind("swipe", 0), std::string::npos) << seq;
    }
    EXPECT_LT(max_step, 25) << seq;
  }
}

TEST(SyntheticEgocentric, FingertipStaysInsideTheScreenWhilePointing) {
  EgocentricConfig c;
  c.sequence = "gestures";
  const EgocentricSensor s(c);
  int inside = 0, total = 0;
  for (int64_t n = 0; n < s.frames(); n += 5) {
    const SensorFrame f = s.render(n);
    const auto& sc = f.truth.screen_corners;
    std::vector<cv::Point2f> quad(sc.begin(), sc.end());
    inside += cv::pointPolygonTest(quad, cv::Point2f(f.truth.fingers[1].joints2d[3]), false) >= 0;
    ++total;
  }
  EXPECT_GT(inside, 0.9 * total);
}

TEST(SyntheticEgocentric, NodeOutputs) {
  NodeRunner r("type: synthetic_egocentric\nparams: { sequence: swipe_right, frames: 2 }");
  ASSERT_TRUE(r.step());
  EXPECT_EQ(r.output("frame").get<cv::Mat>().size(), cv::Size(800, 600));
  const GroundTruth& g = r.output("truth").get<GroundTruth>();
  EXPECT_TRUE(g.egocentric);
  EXPECT_EQ(g.gesture, "hover");
  const nlohmann::json j = r.output("truth").to_json();
  EXPECT_EQ(j["value"]["screen_corners"].size(), 4u);
}

}  // namespace
}  // namespace hf::synth
