// The geometry of the MediaPipe hand pipeline (plugins/mediapipe_hands/hand_geometry.hpp) on
// constructed inputs: anchors, decoding, weighted NMS, rect transforms and crops, the fingertip
// label-convention adapter.
#include "plugins/mediapipe_hands/hand_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace handflow::mp {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

TEST(SsdAnchors, PalmConfigGives2016FixedSizeAnchorsOnTwoGrids) {
  const std::vector<Anchor> a = ssd_anchors();
  ASSERT_EQ(a.size(), 2016u);  // 24x24x2 (stride 8) + 12x12x6 (three stride-16 layers)
  // First grid: two anchors per cell at cell centres of a 24x24 grid.
  EXPECT_FLOAT_EQ(a[0].x, 0.5f / 24);
  EXPECT_FLOAT_EQ(a[1].x, 0.5f / 24);
  EXPECT_FLOAT_EQ(a[2].x, 1.5f / 24);
  EXPECT_FLOAT_EQ(a[2 * 24].y, 1.5f / 24);
  // Second grid starts after 1152 anchors: six per cell on 12x12.
  EXPECT_FLOAT_EQ(a[1152].x, 0.5f / 12);
  EXPECT_FLOAT_EQ(a[1152 + 5].x, 0.5f / 12);
  EXPECT_FLOAT_EQ(a[1152 + 6].x, 1.5f / 12);
  EXPECT_FLOAT_EQ(a.back().x, 11.5f / 12);
  EXPECT_FLOAT_EQ(a.back().y, 11.5f / 12);
  for (const Anchor& x : a) EXPECT_TRUE(x.w == 1.0f && x.h == 1.0f);
}

TEST(SsdAnchors, WithoutFixedSizeScalesFollowTheLayerInterpolation) {
  SsdAnchorOptions o;
  o.fixed_anchor_size = false;
  const std::vector<Anchor> a = ssd_anchors(o);
  ASSERT_EQ(a.size(), 2016u);
  EXPECT_NEAR(a[0].w, 0.1484375f, 1e-6);  // layer 0: min scale
  const float s1 = 0.1484375f + (0.75f - 0.1484375f) / 3;
  EXPECT_NEAR(a[1].w, std::sqrt(0.1484375f * s1), 1e-6);             // interpolated
  EXPECT_NEAR(a[1152 + 5].w, 1.0f * std::sqrt(0.75f * 1.0f), 1e-6);  // last layer, next = 1
}

TEST(DecodeDetections, AppliesAnchorsScaleSigmoidAndThreshold) {
  std::vector<Anchor> anchors = {{0.25f, 0.5f, 1, 1}, {0.75f, 0.5f, 1, 1}};
  std::vector<float> boxes(2 * 18, 0.0f), logits = {2.0f, -2.0f};
  boxes[0] = 19.2f;                   // +0.1 of the input in x
  boxes[1] = -9.6f;                   // -0.05 in y
  boxes[2] = 38.4f;                   // w 0.2
  boxes[3] = 57.6f;                   // h 0.3
  boxes[4] = 0.0f, boxes[5] = 19.2f;  // keypoint 0 at the anchor + (0, 0.1)
  const auto d = decode_detections(boxes.data(), logits.data(), anchors);
  ASSERT_EQ(d.size(), 1u);  // sigmoid(-2) = 0.12 < 0.5
  EXPECT_NEAR(d[0].score, 1 / (1 + std::exp(-2.0f)), 1e-6);
  EXPECT_NEAR(d[0].box.x + d[0].box.width / 2, 0.35f, 1e-6);
  EXPECT_NEAR(d[0].box.y + d[0].box.height / 2, 0.45f, 1e-6);
  EXPECT_NEAR(d[0].box.width, 0.2f, 1e-6);
  EXPECT_NEAR(d[0].box.height, 0.3f, 1e-6);
  EXPECT_NEAR(d[0].keypoints[0].x, 0.25f, 1e-6);
  EXPECT_NEAR(d[0].keypoints[0].y, 0.6f, 1e-6);
}

Detection box(float x, float y, float w, float h, float score) {
  Detection d;
  d.box = {x, y, w, h};
  d.score = score;
  for (auto& k : d.keypoints) k = {x, y};
  return d;
}

TEST(WeightedNms, MergesOverlapsByScoreWeightAndKeepsSeparateBoxes) {
  // Two overlapping boxes (IoU 0.6) and a far one.
  std::vector<Detection> in = {box(0.0f, 0.0f, 1.0f, 1.0f, 0.6f), box(0.5f, 0.5f, 1.0f, 1.0f, 0.7f),
                               box(0.25f, 0.0f, 1.0f, 1.0f, 0.9f)};
  EXPECT_NEAR(iou(in[0].box, in[2].box), 0.75f / 1.25f, 1e-6);
  in.push_back(box(10.0f, 10.0f, 1.0f, 1.0f, 0.8f));
  const auto out = weighted_nms(in, 0.3f);
  // Cluster of 0.9 holds 0.6 (IoU 0.6) and 0.7 (IoU with box 2: 0.375/1.625 = 0.23 -> not).
  ASSERT_EQ(out.size(), 3u);
  EXPECT_FLOAT_EQ(out[0].score, 0.9f);
  EXPECT_NEAR(out[0].box.x, (0.9f * 0.25f + 0.6f * 0.0f) / 1.5f, 1e-6);
  EXPECT_NEAR(out[0].keypoints[3].x, (0.9f * 0.25f) / 1.5f, 1e-6);
  EXPECT_NEAR(out[0].box.width, 1.0f, 1e-6);
  EXPECT_FLOAT_EQ(out[1].score, 0.8f);
  EXPECT_FLOAT_EQ(out[2].score, 0.7f);
  EXPECT_NEAR(out[2].box.x, 0.5f, 1e-6);
  EXPECT_EQ(weighted_nms(in, 0.3f, 1).size(), 1u);
  EXPECT_EQ(weighted_nms(in, 0.99f).size(), 4u);  // nothing overlaps that much
  EXPECT_TRUE(weighted_nms({}, 0.3f).empty());
}

TEST(HandRect, MapsTensorPixelsToRotatedImagePositions) {
  HandRect r;
  r.center = {100, 50};
  r.width = r.height = 40;
  r.rotation = kPi / 2;  // the tensor's x axis points down the image
  const cv::Point2f c = r.to_image(112, 112, 224, 224);
  EXPECT_NEAR(c.x, 100, 1e-4);
  EXPECT_NEAR(c.y, 50, 1e-4);
  const cv::Point2f right = r.to_image(224, 112, 224, 224);  // middle of the right edge
  EXPECT_NEAR(right.x, 100, 1e-4);
  EXPECT_NEAR(right.y, 70, 1e-4);
  EXPECT_TRUE(r.contains({100, 69}));
  EXPECT_FALSE(r.contains({100, 71}));
}

TEST(HandRect, CropTensorShowsTheRectContentRotated) {
  // A white pixel at (120, 50) in a black image and a rect centred at (100, 50), rotated 90 deg:
  // the brightest tensor pixel must map back onto the dot.
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  img.at<cv::Vec3b>(50, 120) = cv::Vec3b(255, 255, 255);  // centre (120.5, 50.5)
  HandRect r;
  r.center = {100, 50};
  r.width = r.height = 64;
  r.rotation = kPi / 2;
  std::vector<float> t(64 * 64 * 3);
  rect_to_tensor(img, r, 64, t.data(), cv::BORDER_CONSTANT);
  cv::Mat m(64, 64, CV_32FC3, t.data()), g;
  cv::cvtColor(m, g, cv::COLOR_RGB2GRAY);
  cv::Point best;
  cv::minMaxLoc(g, nullptr, nullptr, nullptr, &best);
  const cv::Point2f back = r.to_image(best.x + 0.5f, best.y + 0.5f, 64, 64);
  EXPECT_NEAR(back.x, 120.5, 0.75);  // one tensor pixel = one image pixel here
  EXPECT_NEAR(back.y, 50.5, 0.75);
}

TEST(RectTransforms, PalmRectIsRotatedScaledShiftedSquare) {
  Detection d;
  d.box = {90, 80, 20, 40};     // centre (100, 100)
  d.keypoints[0] = {100, 120};  // wrist below
  d.keypoints[2] = {100, 80};   // middle knuckle above: already upright
  HandRect r = palm_to_hand_rect(d);
  EXPECT_NEAR(r.rotation, 0, 1e-6);
  EXPECT_NEAR(r.width, 2.6f * 40, 1e-4);
  EXPECT_NEAR(r.height, 2.6f * 40, 1e-4);
  EXPECT_NEAR(r.center.x, 100, 1e-4);
  EXPECT_NEAR(r.center.y, 100 - 0.5f * 40, 1e-4);  // shifted towards the fingers
  // Fingers pointing right: rotation +90 deg (clockwise on screen is positive), shift to the right.
  d.keypoints[0] = {80, 100};
  d.keypoints[2] = {120, 100};
  r = palm_to_hand_rect(d);
  EXPECT_NEAR(r.rotation, kPi / 2, 1e-5);
  EXPECT_NEAR(r.center.x, 100 + 0.5f * 40, 1e-4);
  EXPECT_NEAR(r.center.y, 100, 1e-4);
}

TEST(RectTransforms, LandmarkRectFollowsTheHandAxisAndIsInvariantToRotation) {
  // An upright synthetic hand: wrist at the bottom, knuckles above, fingers further up.
  std::array<cv::Point2f, 21> p;
  for (int i = 0; i < 21; ++i) {
    const int finger = i == 0 ? 2 : (i - 1) / 4, joint = i == 0 ? 0 : (i - 1) % 4;
    p[i] = {100.0f + 10.0f * (finger - 2), 170.0f - 15.0f * joint};
  }
  p[0] = {100, 200};
  const HandRect up = landmarks_to_hand_rect(p);
  EXPECT_NEAR(up.rotation, 0, 1e-5);
  // Rotating every point by 90 deg about (100, 200) rotates the rect the same way.
  std::array<cv::Point2f, 21> q;
  for (int i = 0; i < 21; ++i) q[i] = {100 - (p[i].y - 200), 200 + (p[i].x - 100)};
  const HandRect turned = landmarks_to_hand_rect(q);
  EXPECT_NEAR(turned.rotation, kPi / 2, 1e-4);  // fingers pointing right: +90 deg
  EXPECT_NEAR(turned.width, up.width, 1e-3);
  const cv::Point2f c(100 - (up.center.y - 200), 200 + (up.center.x - 100));
  EXPECT_NEAR(turned.center.x, c.x, 1e-3);
  EXPECT_NEAR(turned.center.y, c.y, 1e-3);
  // Square, 2x the longer side of the box of the palm subset (x 80..120, y 140..200), shifted
  // by 0.1 of its height towards the fingers.
  EXPECT_FLOAT_EQ(up.width, up.height);
  EXPECT_NEAR(up.width, 2.0f * 60.0f, 1e-3);
  EXPECT_NEAR(up.center.x, 100, 1e-3);
  EXPECT_NEAR(up.center.y, 170 - 0.1f * 60, 1e-3);
}

float dist(cv::Point2f a, cv::Point2f b) {
  return static_cast<float>(cv::norm(a - b));
}

TEST(AdaptTip, MovesAlongAndAcrossTheLastSegment) {
  constexpr float kTol = 1e-4f;                   // float arithmetic on coordinates ~100
  const cv::Point2f dip(100, 100), tip(100, 80);  // pointing up, |dip -> tip| = 20 px
  EXPECT_LT(dist(adapt_tip(dip, tip, true, 0, 0), tip), kTol) << "0/0 is the landmark itself";
  EXPECT_LT(dist(adapt_tip(dip, tip, true, 0.5, 0), {100, 70}), kTol);
  EXPECT_LT(dist(adapt_tip(dip, tip, true, -0.25, 0), {100, 85}), kTol) << "towards the DIP";
  EXPECT_LT(dist(adapt_tip(dip, tip, true, -1, 0), dip), kTol) << "-1 is the DIP";
  // Clockwise of "up" on screen (y down) is +x; the other hand gets -x.
  EXPECT_LT(dist(adapt_tip(dip, tip, true, 0, 0.25), {105, 80}), kTol);
  EXPECT_LT(dist(adapt_tip(dip, tip, false, 0, 0.25), {95, 80}), kTol);
  // The offset turns with the finger: pointing right (+x, 30 px), clockwise is +y.
  const cv::Point2f a = adapt_tip({10, 40}, {40, 40}, true, -0.2, 0.1);
  EXPECT_LT(dist(a, {34, 43}), kTol);
  // A mirrored image (x -> 200 - x) with the other hand gives the mirrored point.
  const cv::Point2f b = adapt_tip({190, 40}, {160, 40}, false, -0.2, 0.1);
  EXPECT_NEAR(b.x, 200 - a.x, kTol);
  EXPECT_NEAR(b.y, a.y, kTol);
  // A degenerate segment leaves the tip where it is.
  EXPECT_LT(dist(adapt_tip(tip, tip, true, 0.5, 0.5), tip), kTol);
}

}  // namespace
}  // namespace handflow::mp
