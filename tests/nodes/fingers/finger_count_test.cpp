// Finger counts on rendered hands with known extended fingers (nodes/synth's kinematic hand,
// hidden fingers curled into the palm): contour_finger_count on the rendered silhouette and
// landmark_finger_count on the model's joints projected as MediaPipe's 21 landmarks. Both
// against the posture's own extended set; no hand = no count.
#include <gtest/gtest.h>

#include <bit>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/fingers/contour_finger_count.hpp"
#include "nodes/fingers/landmark_finger_count.hpp"
#include "nodes/synth/hand_model.hpp"
#include "nodes/synth/raster.hpp"
#include "nodes/types/hand_types.hpp"

namespace {

using hf::synth::HandModel;

hf::synth::HandPose pose_for(double roll_deg) {
  hf::synth::HandPose pose;
  pose.R = hf::synth::rotate_camera_axes(hf::synth::palm_facing_camera(), 0, 0, roll_deg);
  pose.t = {0, 40, 450};  // the forearm leaves the image at the bottom
  return pose;
}

// The silhouette of the hand with the fingers of `visible` (bit i = finger i) extended.
cv::Mat silhouette(unsigned visible, double roll_deg) {
  const hf::synth::Camera cam;
  const hf::synth::Rasterizer raster(cam);
  hf::synth::Buffers buf;
  buf.reset(cam);
  for (const auto& c :
       HandModel().capsules(hf::synth::occlusion_posture(visible), pose_for(roll_deg), 1.0, true))
    raster.draw(hf::synth::Primitive::capsule(c.a, c.b, c.r, c.label, 0), buf);
  return buf.label != 0;
}

// The model's joints as MediaPipe's landmarks: wrist 0, thumb CMC 1, MCP 2, IP 3, tip 4, then
// MCP, PIP, DIP, tip of each finger; image pixels, z relative to the wrist in pixels.
hf::HandLandmarks landmarks(unsigned visible, double roll_deg) {
  const hf::synth::HandPose pose = pose_for(roll_deg);
  const hf::synth::HandSkeleton s =
      HandModel().skeleton(hf::synth::occlusion_posture(visible), pose, 1.0);
  const hf::synth::Camera cam;
  const auto to_cam = [&](const cv::Vec3d& v) { return cv::Point3d(pose.R * v + pose.t); };
  std::array<cv::Point3d, 21> p;
  p[0] = to_cam({0, -58, 0});
  p[1] = to_cam(hf::synth::default_dimensions().thumb_cmc);
  p[2] = s.joints[0][0], p[3] = s.joints[0][2], p[4] = s.joints[0][3];
  for (int f = 1; f < 5; ++f)
    for (int j = 0; j < 4; ++j) p[static_cast<size_t>(4 * f + 1 + j)] = s.joints[f][j];
  hf::HandLandmarks h;
  h.presence = 1;
  for (size_t i = 0; i < 21; ++i) {
    const cv::Point2d q = cam.project(p[i]);
    h.points[i] = cv::Point3f(static_cast<float>(q.x), static_cast<float>(q.y),
                              static_cast<float>((p[i].z - p[0].z) * cam.fx / p[0].z));
  }
  return h;
}

std::array<bool, 5> bits(unsigned visible) {
  std::array<bool, 5> b{};
  for (int f = 0; f < 5; ++f) b[static_cast<size_t>(f)] = visible & (1u << f);
  return b;
}

// Postures: open hand, fist, one..four fingers as people count, thumb and index, index and
// little.
const unsigned kPostures[] = {0b11111, 0b00000, 0b00010, 0b00110, 0b01110,
                              0b11110, 0b00011, 0b10010, 0b00001};

}  // namespace

TEST(ContourFingerCount, CountsTheExtendedFingersOfRenderedHands) {
  for (const double roll : {0.0, -20.0, 20.0})
    for (const unsigned visible : kPostures) {
      const cv::Mat mask = silhouette(visible, roll);
      hf::NodeRunner r("type: contour_finger_count");
      r.set("mask", mask);
      r.set("boxes", hf::HandBoxes{{cv::Rect({0, 0}, mask.size())}});
      r.step();
      const auto* c = r.get<hf::FingerCounts>("counts");
      ASSERT_NE(c, nullptr) << "visible " << visible << ", roll " << roll;
      ASSERT_EQ(c->hands.size(), 1u);
      EXPECT_EQ(c->hands[0].count, std::popcount(visible))
          << "visible " << visible << ", roll " << roll;
      EXPECT_EQ(c->hands[0].tips.size(), static_cast<size_t>(c->hands[0].count));
      if (visible == 0b11111) {
        EXPECT_EQ(c->hands[0].extended, bits(visible));
      }
    }
}

TEST(ContourFingerCount, NoBoxOrNoContourIsNoCount) {
  const cv::Mat mask = silhouette(0b11111, 0);
  hf::NodeRunner r("type: contour_finger_count");
  r.set("mask", mask);
  r.step();  // no boxes: no hand
  EXPECT_TRUE(r.output("counts").empty());
  r.set("mask", cv::Mat(cv::Mat::zeros(mask.size(), CV_8UC1)));
  r.set("boxes", hf::HandBoxes{{cv::Rect(0, 0, 100, 100)}});
  r.step();  // a box without skin: no hand, not a count of 0
  EXPECT_TRUE(r.output("counts").empty());
  r.set("mask", cv::Mat());
  r.set("boxes", hf::HandBoxes{{cv::Rect(0, 0, 100, 100)}});
  EXPECT_THROW(r.step(), std::exception);
}

// The model's thumb metacarpal sits 22 degrees off its proximal phalanx at rest (its open thumb
// flexes 29 degrees in all, MediaPipe's straight thumbs on epsrc less than 25, the graph's
// threshold); the test allows the model's anatomy that much more.
constexpr const char* kModelThumb = "type: landmark_finger_count\nparams: { thumb_flex_deg: 35 }";

TEST(LandmarkFingerCount, NamesTheExtendedFingersOfModelHands) {
  for (const double roll : {0.0, -30.0, 30.0})
    for (const unsigned visible : kPostures) {
      hf::NodeRunner r(kModelThumb);
      r.set("hands", hf::HandLandmarksList{{landmarks(visible, roll)}});
      r.step();
      const auto* c = r.get<hf::FingerCounts>("counts");
      ASSERT_NE(c, nullptr);
      ASSERT_EQ(c->hands.size(), 1u);
      const auto a = hf::nodes::hand_angles(landmarks(visible, roll), true);
      EXPECT_EQ(c->hands[0].extended, bits(visible))
          << "visible " << visible << ", roll " << roll << "; thumb flexion " << a.flex[0][0]
          << " + " << a.flex[0][1] << ", spread " << a.thumb_spread;
      EXPECT_EQ(c->hands[0].count, std::popcount(visible));
    }
}

TEST(LandmarkFingerCount, TheThumbIsJudgedByItsJointsNotItsReach) {
  // A bent thumb whose tip is still farther from the wrist than its IP joint: extended by the
  // distance rule, folded by its flexion.
  hf::synth::HandAngles a = hf::synth::open_hand();
  a.finger[0].base = 30, a.finger[0].middle = 40;
  const hf::synth::HandPose pose = pose_for(0);
  const hf::synth::HandSkeleton s = HandModel().skeleton(a, pose, 1.0);
  hf::HandLandmarks h = landmarks(0b11111, 0);
  const hf::synth::Camera cam;
  const auto put = [&](size_t i, const cv::Point3d& q) {
    const cv::Point2d px = cam.project(q);
    h.points[i] = cv::Point3f(static_cast<float>(px.x), static_cast<float>(px.y),
                              static_cast<float>((q.z - pose.t[2]) * cam.fx / pose.t[2]));
  };
  put(2, s.joints[0][0]), put(3, s.joints[0][2]), put(4, s.joints[0][3]);
  const auto wrist = h.points[0];
  EXPECT_GT(cv::norm(h.points[4] - wrist), cv::norm(h.points[3] - wrist));
  hf::nodes::LandmarkFingerCountParams p;
  p.thumb_flex_deg = 35;  // as kModelThumb
  const hf::FingerCount c = hf::nodes::count_fingers_from_landmarks(h, p);
  EXPECT_FALSE(c.extended[0]);
  EXPECT_EQ(c.count, 4);
}

TEST(LandmarkFingerCount, NoHandIsNoCount) {
  hf::NodeRunner r("type: landmark_finger_count");
  r.step();
  EXPECT_TRUE(r.output("counts").empty());
  r.set("hands", hf::HandLandmarksList{});
  r.step();
  EXPECT_TRUE(r.output("counts").empty());
  r.set("landmarks", landmarks(0b00110, 0));  // one hand on the single-hand input
  r.step();
  ASSERT_NE(r.get<hf::FingerCounts>("counts"), nullptr);
  EXPECT_EQ(r.get<hf::FingerCounts>("counts")->hands[0].count, 2);
}
