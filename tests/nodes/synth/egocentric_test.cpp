#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::vector<cv::Point2f> quad_of(const std::array<cv::Point2d, 4>& q) {
  return {q.begin(), q.end()};
}

// Every display style renders an 800x600 frame; the visible ones put the whole lit area inside
// the image as a convex quadrilateral of a plausible size, `none` says there is no screen.
TEST(SyntheticEgocentric, EveryDisplayStyleRenders) {
  for (const std::string style : {"laptop", "monitor", "tv", "none", "random"}) {
    for (int64_t seed : {1, 2, 3, 4}) {
      EgocentricConfig c;
      c.sequence = "hover";
      c.display = style;
      c.seed = seed;
      const EgocentricSensor s(c);
      const SensorFrame f = s.render(10);
      const GroundTruth& g = f.truth;
      ASSERT_EQ(f.color.size(), cv::Size(800, 600)) << style;
      ASSERT_EQ(f.color.type(), CV_8UC3);
      if (style != "random") {
        EXPECT_EQ(g.display, style);
      }
      EXPECT_EQ(g.screen_visible, g.display != "none") << style << " seed " << seed;
      if (!g.screen_visible) continue;
      for (const cv::Point2d& p : g.screen_corners) {
        EXPECT_GE(p.x, 0) << style << " seed " << seed;
        EXPECT_GE(p.y, 0) << style << " seed " << seed;
        EXPECT_LT(p.x, 800) << style << " seed " << seed;
        EXPECT_LT(p.y, 600) << style << " seed " << seed;
      }
      const std::vector<cv::Point2f> q = quad_of(g.screen_corners);
      EXPECT_TRUE(cv::isContourConvex(q)) << style << " seed " << seed;
      const double area = cv::contourArea(q);
      EXPECT_GT(area, 150 * 90) << style << " seed " << seed;
      EXPECT_LT(area, 700 * 450) << style << " seed " << seed;
      // The bezel surrounds the lit area.
      for (const cv::Point2d& b : g.bezel_corners)
        EXPECT_LT(cv::pointPolygonTest(q, cv::Point2f(b), false), 0) << style << " seed " << seed;
    }
  }
}

// With a bright wallpaper the lit area is where the truth says: its interior (the quad shrunk by
// 15 % towards its centre) is bright, a thin ring just outside it (half the bezel's width out,
// at least 1.5 px) is the dark bezel. Hand pixels and the corners' neighbourhood are left out; the
// ring's median ignores a glare spot that may reach the bezel.
TEST(SyntheticEgocentric, LitAreaIsWhereTheTruthSays) {
  for (const std::string style : {"laptop", "monitor", "tv"}) {
    for (int64_t seed : {1, 2, 3}) {
      EgocentricConfig c;
      c.sequence = "hover";
      c.display = style;
      c.wallpaper = "bright";
      c.seed = seed;
      c.motion_blur = 0;
      const EgocentricSensor s(c);
      const SensorFrame f = s.render(5);
      const auto& sc = f.truth.screen_corners;
      const auto& bc = f.truth.bezel_corners;
      const cv::Point2d centre = (sc[0] + sc[1] + sc[2] + sc[3]) * 0.25;
      std::array<cv::Point2d, 4> inner;
      for (int i = 0; i < 4; ++i) inner[i] = centre + (sc[i] - centre) * 0.85;
      cv::Mat in_mask(f.color.size(), CV_8U, cv::Scalar(0));
      std::vector<cv::Point> poly;
      for (const auto& p : inner) poly.emplace_back(cvRound(p.x), cvRound(p.y));
      cv::fillConvexPoly(in_mask, poly, cv::Scalar(255));
      in_mask.setTo(0, f.mask);
      cv::Mat grey;
      cv::cvtColor(f.color, grey, cv::COLOR_BGR2GRAY);
      const double interior = cv::mean(grey, in_mask)[0];
      std::vector<double> ring;
      for (int i = 0; i < 4; ++i) {
        const cv::Point2d a = sc[i], b = sc[(i + 1) % 4], ba = bc[i], bb = bc[(i + 1) % 4];
        cv::Point2d n(b.y - a.y, a.x - b.x);  // outward for a clockwise (image) quad
        n *= 1.0 / cv::norm(n);
        if (n.dot(a - centre) < 0) n = -n;
        const double width = 0.5 * ((ba - a).dot(n) + (bb - b).dot(n));
        const double off = std::max(1.5, 0.5 * width);
        for (double t = 0.1; t <= 0.9; t += 0.01) {
          const cv::Point2d p = a + (b - a) * t + n * off;
          if (f.mask.at<uint8_t>(cvRound(p.y), cvRound(p.x))) continue;
          ring.push_back(grey_at(f.color, p));
        }
      }
      const double bezel = median_of(ring);
      // Measured (seeds 1-3): interior 156-249, ring 20-61 (the glass reflects the room, and
      // the laptop's 2-3 px bezel takes some of the lit area's blur).
      EXPECT_GT(interior, 100) << style << " seed " << seed;
      EXPECT_LT(bezel, 80) << style << " seed " << seed;
      EXPECT_LT(bezel, 0.35 * interior) << style << " seed " << seed;
    }
  }
}

// The same seed renders the same frame and truth twice, whatever the style.
TEST(SyntheticEgocentric, SameSeedSameFrame) {
  for (const std::string style : {"laptop", "monitor", "tv", "none", "random"}) {
    EgocentricConfig c;
    c.sequence = "swipe_left";
    c.display = style;
    c.seed = 7;
    const EgocentricSensor a(c), b(c);
    const SensorFrame fa = a.render(12), fb = b.render(12);
    EXPECT_EQ(cv::norm(fa.color, fb.color, cv::NORM_INF), 0) << style;
    EXPECT_EQ(nlohmann::json(fa.truth).dump(), nlohmann::json(fb.truth).dump()) << style;
    c.seed = 8;
    const SensorFrame fc = EgocentricSensor(c).render(12);
    EXPECT_GT(cv::norm(fa.color, fc.color, cv::NORM_L1), 0) << style;
  }
}

// The truth's JSON keeps whether a screen is in view and the style, and reads old datasets
// (without those keys) as a lit laptop.
TEST(SyntheticEgocentric, TruthJsonKeepsTheScreenFlag) {
  EgocentricConfig c;
  c.sequence = "hover";
  c.display = "none";
  const GroundTruth g = EgocentricSensor(c).render(0).truth;
  nlohmann::json j = g;
  EXPECT_EQ(j["screen_visible"], false);
  EXPECT_EQ(j["display"], "none");
  const GroundTruth back = j.get<GroundTruth>();
  EXPECT_FALSE(back.screen_visible);
  EXPECT_EQ(back.display, "none");
  EXPECT_EQ(back.screen_corners[2], g.screen_corners[2]);
  j.erase("screen_visible");
  j.erase("display");
  const GroundTruth old = j.get<GroundTruth>();
  EXPECT_TRUE(old.screen_visible);
  EXPECT_EQ(old.display, "laptop");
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
  EXPECT_EQ(j["value"]["screen_visible"], true);
  EXPECT_EQ(j["value"]["display"], "laptop");
}

}  // namespace
}  // namespace hf::synth
