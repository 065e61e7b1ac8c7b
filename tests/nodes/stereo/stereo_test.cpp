#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <utility>
#include <vector>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/skin/convexity.hpp"
#include "nodes/skin/skin_mask.hpp"
#include "nodes/stereo/hand_features.hpp"
#include "nodes/stereo/stereo_rectify.hpp"
#include "nodes/stereo/stereo_triangulate.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/synth/stereo_rig.hpp"
#include "tests/common/contours.hpp"

namespace hf {
namespace {

namespace fs = std::filesystem;

// A drawn right hand, palm towards the viewer, fingers up: a palm disk, five capsule fingers at
// known angles and lengths (the thumb low on the image right, apart from the others), and a
// forearm down to the image border. The true tips are the capsule ends. thumb_bend_deg != 0: the
// thumb runs straight to a knuckle 105 px from the palm centre and bends there by that much
// towards the fingers, its last segment 36 px long.
struct DrawnHand {
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::Point2f palm{320, 300};
  std::vector<cv::Point2f> tips;  // thumb, index, middle, ring, little
};

DrawnHand draw_hand(bool mirror = false, double thumb_bend_deg = 0) {
  DrawnHand h;
  const float r = 60, w = 11;  // palm radius, finger half-width
  cv::circle(h.mask, h.palm, static_cast<int>(r), 255, cv::FILLED);
  cv::rectangle(h.mask, cv::Point(285, 300), cv::Point(355, 479), 255, cv::FILLED);
  // angle from the image's up direction (positive towards the thumb), length from the palm centre
  const double angle[5] = {70, 22, 3, -15, -33}, length[5] = {125, 165, 180, 165, 140};
  for (int i = 0; i < 5; ++i) {
    const double a = (mirror ? -angle[i] : angle[i]) * CV_PI / 180;
    const cv::Point2f dir(static_cast<float>(std::sin(a)), static_cast<float>(-std::cos(a)));
    if (i == 0 && thumb_bend_deg != 0) {
      const double b = (mirror ? -1 : 1) * (angle[0] - thumb_bend_deg) * CV_PI / 180;
      const cv::Point2f last(static_cast<float>(std::sin(b)), static_cast<float>(-std::cos(b)));
      const cv::Point2f knuckle = h.palm + dir * 105.0f, end = knuckle + last * 36.0f;
      cv::line(h.mask, h.palm, knuckle, 255, static_cast<int>(2 * w), cv::LINE_8);
      cv::circle(h.mask, knuckle, static_cast<int>(w), 255, cv::FILLED);
      cv::line(h.mask, knuckle, end, 255, static_cast<int>(2 * w), cv::LINE_8);
      cv::circle(h.mask, end, static_cast<int>(w), 255, cv::FILLED);
      h.tips.push_back(end + last * w);
      continue;
    }
    const cv::Point2f end = h.palm + dir * static_cast<float>(length[i] - w);
    cv::line(h.mask, h.palm, end, 255, static_cast<int>(2 * w), cv::LINE_8);
    cv::circle(h.mask, end, static_cast<int>(w), 255, cv::FILLED);
    h.tips.push_back(h.palm + dir * static_cast<float>(length[i]));
  }
  return h;
}

TEST(HandFeatures, DrawnHandTipsDefectsPalmAndLabels) {
  for (bool mirror : {false, true}) {
    const DrawnHand h = draw_hand(mirror);
    NodeRunner r("type: hand_features\nparams: { defect_depth_px: 20 }");
    r.set("contour", largest_contour(h.mask));
    r.step();
    const auto* f = r.get<HandFeatures2D>("features");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(f->tips.size(), 5u) << "mirror " << mirror;  // the forearm cut is not a tip
    // Each true tip has a detected tip within 8 px (the mean of the cap's hull vertices sits a
    // little inside the extreme point).
    for (int i = 0; i < 5; ++i) {
      double best = 1e9;
      for (const auto& t : f->tips) best = std::min(best, cv::norm(t - h.tips[i]));
      EXPECT_LT(best, 8) << "finger " << i << " mirror " << mirror;
    }
    // 4 gaps between the fingers, plus the two where the thumb and little finger meet the palm.
    EXPECT_GE(f->defects.size(), 4u);
    EXPECT_LT(cv::norm(f->palm - h.palm), 6);
    EXPECT_NEAR(f->palm_radius, 60, 4);
    ASSERT_TRUE(f->labelled());
    EXPECT_LT(cv::norm(f->tips[f->thumb] - h.tips[0]), 8) << "mirror " << mirror;
    EXPECT_LT(cv::norm(f->tips[f->middle] - h.tips[2]), 8) << "mirror " << mirror;
  }
}

// tip: apex finds the capsule ends (the drawn true tips) to sub-pixel accuracy on every finger,
// also the slanted thumb, where the paper's hull-vertex mean sits several pixels down the finger.
// hand_features given the contour's hull (as hand_contour hands it on) = computing it itself.
TEST(HandFeatures, PrecomputedHullGivesTheSameFeatures) {
  for (bool mirror : {false, true}) {
    const std::vector<cv::Point> c = largest_contour(draw_hand(mirror).mask).points;
    const nodes::Convexity cx = nodes::convexity(c, 20);
    nodes::HandFeaturesParams p;
    p.notch_fill_px = 20;
    const HandFeatures2D a = nodes::extract_hand_features(c, p, {640, 480});
    const HandFeatures2D b = nodes::extract_hand_features(c, p, {640, 480}, &cx.hull);
    ASSERT_EQ(a.tips.size(), b.tips.size());
    for (size_t i = 0; i < a.tips.size(); ++i) EXPECT_EQ(a.tips[i], b.tips[i]);
    EXPECT_EQ(a.defects, b.defects);
    EXPECT_EQ(a.palm, b.palm);
    EXPECT_EQ(a.thumb, b.thumb);
    EXPECT_EQ(a.middle, b.middle);
    EXPECT_EQ(a.tips.size(), 5u);
  }
}

TEST(HandFeatures, ApexTipsAreTheFingerEnds) {
  for (bool mirror : {false, true}) {
    const DrawnHand h = draw_hand(mirror);
    const HandContour c = largest_contour(h.mask);
    nodes::HandFeaturesParams apex, mean;
    mean.tip = "hull_mean";
    const HandFeatures2D fa = nodes::extract_hand_features(c.points, apex, c.image_size);
    const HandFeatures2D fm = nodes::extract_hand_features(c.points, mean, c.image_size);
    ASSERT_EQ(fa.tips.size(), 5u);
    ASSERT_EQ(fm.tips.size(), 5u);
    for (int i = 0; i < 5; ++i) {
      double best_apex = 1e9, best_mean = 1e9;
      for (const auto& t : fa.tips) best_apex = std::min(best_apex, cv::norm(t - h.tips[i]));
      for (const auto& t : fm.tips) best_mean = std::min(best_mean, cv::norm(t - h.tips[i]));
      EXPECT_LT(best_apex, 1.5) << "finger " << i << " mirror " << mirror;
      EXPECT_LE(best_apex, best_mean + 0.25) << "finger " << i << " mirror " << mirror;
    }
    ASSERT_TRUE(fa.labelled());
    EXPECT_LT(cv::norm(fa.tips[fa.thumb] - h.tips[0]), 1.5);
  }
}

// distal_ratio: a bent finger's end lies along its last segment, not along the whole finger's
// major axis; the extreme point along that axis sits on the side of the rounded end (on the
// synthetic hand's bent thumb by ~4 px across the finger, with its true silhouette). Here the
// drawn thumb bends by 40 deg 105 px from the palm centre (1.75 palm radii).
TEST(HandFeatures, DistalAxisFindsTheEndOfABentFinger) {
  for (bool mirror : {false, true}) {
    const DrawnHand h = draw_hand(mirror, 40);
    const HandContour c = largest_contour(h.mask);
    nodes::HandFeaturesParams whole, distal;
    distal.distal_ratio = 0.9;
    const HandFeatures2D fw = nodes::extract_hand_features(c.points, whole, c.image_size);
    const HandFeatures2D fd = nodes::extract_hand_features(c.points, distal, c.image_size);
    ASSERT_TRUE(fw.labelled() && fd.labelled()) << "mirror " << mirror;
    EXPECT_GT(cv::norm(fw.tips[fw.thumb] - h.tips[0]), 2) << "mirror " << mirror;  // 2.8 px
    EXPECT_LT(cv::norm(fd.tips[fd.thumb] - h.tips[0]), 1.5) << "mirror " << mirror;
    // The straight fingers keep their tips.
    for (int i = 1; i < 5; ++i) {
      double best = 1e9;
      for (const auto& t : fd.tips) best = std::min(best, cv::norm(t - h.tips[i]));
      EXPECT_LT(best, 1.5) << "finger " << i << " mirror " << mirror;
    }
  }
}

TEST(HandFeatures, PalmCentreIgnoresAThickArm) {
  // Fig. 4c/d: an arm wider than the palm would hold the global distance maximum.
  DrawnHand h = draw_hand();
  cv::rectangle(h.mask, cv::Point(240, 380), cv::Point(400, 479), 255, cv::FILLED);
  cv::Mat dist;
  cv::distanceTransform(h.mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Point global;
  cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &global);
  ASSERT_GT(global.y, 380);  // the construction does what the test needs
  const HandFeatures2D f =
      nodes::extract_hand_features(largest_contour(h.mask).points, {}, h.mask.size());
  EXPECT_LT(f.palm.y, 370);
  EXPECT_TRUE(f.palm_box.contains(cv::Point(f.palm)));
}

// A random blob mask (blurred uniform noise below `level`) with at least one background pixel
// (without any, the in-box and OpenCV's transforms both give "far", in different numbers).
cv::Mat random_blobs(cv::RNG& rng, cv::Size s, double level) {
  cv::Mat noise(s, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::blur(noise, noise, {9, 9});
  cv::Mat fill = noise < level;
  fill.at<uchar>(rng.uniform(0, s.height), rng.uniform(0, s.width)) = 0;
  return fill;
}

// box_distance_transform against cv::distanceTransform (DIST_MASK_PRECISE) on random blob masks of
// odd sizes (single rows and columns), boxes inside, on the border and the whole image.
TEST(HandFeatures, BoxDistanceTransformEqualsOpenCvs) {
  cv::RNG rng(5);
  const cv::Size sizes[] = {{208, 355}, {1, 1}, {37, 1}, {1, 23}, {64, 64}, {301, 97}};
  for (const cv::Size s : sizes)
    for (double level : {0.35, 0.5, 0.62}) {
      const cv::Mat fill = random_blobs(rng, s, level);
      cv::Mat want;
      cv::distanceTransform(fill, want, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      const cv::Rect boxes[] = {{0, 0, s.width, s.height},
                                {s.width / 3, s.height / 4, (s.width + 1) / 2, (s.height + 1) / 2},
                                {s.width - 1, 0, 1, s.height}};
      for (const cv::Rect& b : boxes) {
        const cv::Mat got = nodes::box_distance_transform(fill, b);
        ASSERT_EQ(got.size(), b.size());
        double err = 0;
        cv::minMaxLoc(cv::abs(got - want(b)), nullptr, &err);
        EXPECT_LE(err, 1e-4) << s << " level " << level << " box " << b;
      }
    }
}

// box_distance_peak (the envelope only on the rows that can reach the plateau) against the maximum
// and the plateau centroid of the full in-box transform, on the same random masks and boxes, and
// plateaus of 0, 1, 3 and 12 px (graphs/ng2014_stereo_ar.yaml's).
TEST(HandFeatures, BoxDistancePeakEqualsTheFullTransformsPeak) {
  cv::RNG rng(11);
  const cv::Size sizes[] = {{208, 355}, {1, 1}, {37, 1}, {1, 23}, {64, 64}, {301, 97}};
  for (const cv::Size s : sizes)
    for (double level : {0.35, 0.5, 0.62}) {
      const cv::Mat fill = random_blobs(rng, s, level);
      const cv::Rect boxes[] = {{0, 0, s.width, s.height},
                                {s.width / 3, s.height / 4, (s.width + 1) / 2, (s.height + 1) / 2},
                                {s.width - 1, 0, 1, s.height}};
      for (const cv::Rect& b : boxes)
        for (double plateau : {0.0, 1.0, 3.0, 12.0}) {
          const cv::Mat dist = nodes::box_distance_transform(fill, b);
          double max_v = 0;
          cv::minMaxLoc(dist, nullptr, &max_v);
          const cv::Mat top = dist >= static_cast<float>(max_v - plateau);
          const cv::Moments mo = cv::moments(top, true);
          const nodes::DistancePeak got = nodes::box_distance_peak(fill, b, plateau);
          EXPECT_EQ(got.max, static_cast<float>(max_v)) << s << " box " << b;
          ASSERT_EQ(got.count, cv::countNonZero(top)) << s << " box " << b;
          EXPECT_NEAR(got.centroid.x, b.x + mo.m10 / mo.m00, 1e-9) << s << " box " << b;
          EXPECT_NEAR(got.centroid.y, b.y + mo.m01 / mo.m00, 1e-9) << s << " box " << b;
        }
    }
}

// The palm centre from the in-box transform equals the one from OpenCV's transform of the whole
// filled contour (searched in the same box, same plateau rule), for the drawn hand, the hand
// with a thick arm, and a disk with two deep notches whose defects span a tiny box (the inscribed
// circle reaches far beyond it).
TEST(HandFeatures, PalmCentreEqualsTheWholeContoursTransform) {
  std::vector<cv::Mat> masks{draw_hand().mask, draw_hand(true).mask};
  masks.push_back(draw_hand().mask.clone());
  cv::rectangle(masks.back(), cv::Point(240, 380), cv::Point(400, 479), 255, cv::FILLED);
  cv::Mat disk = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::circle(disk, {320, 240}, 150, 255, cv::FILLED);
  cv::rectangle(disk, cv::Point(300, 60), cv::Point(304, 236), 0, cv::FILLED);
  cv::rectangle(disk, cv::Point(336, 60), cv::Point(340, 236), 0, cv::FILLED);
  masks.push_back(disk);
  for (size_t i = 0; i < masks.size(); ++i) {
    const std::vector<cv::Point> c = largest_contour(masks[i]).points;
    const HandFeatures2D f = nodes::extract_hand_features(c, {}, masks[i].size());
    ASSERT_GE(f.defects.size(), 2u) << i;
    cv::Mat fill = cv::Mat::zeros(masks[i].size(), CV_8UC1), dist;
    cv::drawContours(fill, std::vector<std::vector<cv::Point>>{c}, 0, 255, cv::FILLED);
    cv::distanceTransform(fill, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    const cv::Rect box = f.palm_box & cv::Rect(0, 0, fill.cols, fill.rows);
    double max_v = 0;
    cv::minMaxLoc(dist(box), nullptr, &max_v);
    const cv::Moments mo = cv::moments(dist(box) >= static_cast<float>(max_v - 1.0), true);
    const cv::Point2f want(static_cast<float>(box.x + mo.m10 / mo.m00),
                           static_cast<float>(box.y + mo.m01 / mo.m00));
    EXPECT_NEAR(f.palm_radius, max_v, 1e-4) << i;
    EXPECT_LT(cv::norm(f.palm - want), 1e-3) << i << " " << f.palm << " vs " << want;
    if (i == 3) {
      EXPECT_GT(max_v, box.height / 2.0 + 10) << "the construction does what the test needs";
    }
  }
}

// A shallow notch in the palm's side (skin missed in shade at the palm-wrist junction) pulls the
// distance maximum away from it; notch_fill_px fills such defects up to their hull chord first,
// which puts the palm centre back where the notch-free hand has it. Finger gaps (deeper) stay.
TEST(HandFeatures, NotchFillUndoesAShallowPalmNotch) {
  // A palm disk; the notched copy has a 12 px bite out of its left side.
  cv::Mat clean = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::circle(clean, {320, 240}, 80, 255, cv::FILLED);
  cv::Mat notched = clean.clone();
  cv::circle(notched, {240, 240}, 12, 0, cv::FILLED);
  nodes::HandFeaturesParams p;
  const HandFeatures2D ref = nodes::extract_hand_features(largest_contour(clean).points, p, {});
  const HandFeatures2D bad = nodes::extract_hand_features(largest_contour(notched).points, p, {});
  p.notch_fill_px = 20;
  const HandFeatures2D fixed = nodes::extract_hand_features(largest_contour(notched).points, p, {});
  ASSERT_GT(bad.palm.x - ref.palm.x, 3.0) << "the notch must push the plain palm centre away";
  EXPECT_LT(cv::norm(fixed.palm - ref.palm), 1.0) << fixed.palm << " vs " << ref.palm;
  EXPECT_NEAR(fixed.palm_radius, ref.palm_radius, 1.5);
  // Finger gaps are deeper than notch_fill_px: the drawn hand's features do not change.
  const DrawnHand h = draw_hand();
  const HandFeatures2D a =
      nodes::extract_hand_features(largest_contour(h.mask).points, {}, h.mask.size());
  const HandFeatures2D b =
      nodes::extract_hand_features(largest_contour(h.mask).points, p, h.mask.size());
  EXPECT_EQ(a.defects.size(), b.defects.size());
  EXPECT_EQ(a.tips.size(), b.tips.size());
  EXPECT_LT(cv::norm(a.palm - b.palm), 1.5);
}

// Fingers held together (the STB frame): four parallel touching fingers over the palm, the middle
// the longest, the thumb folded away. No gap is a deep defect, so fewer than three tips are found;
// closed_middle labels the middle fingertip alone (and only with the rule on).
TEST(HandFeatures, ClosedFingersGiveTheMiddleTipOnly) {
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  const cv::Point2f palm(320, 300);
  cv::circle(mask, palm, 60, 255, cv::FILLED);
  cv::rectangle(mask, cv::Point(285, 300), cv::Point(355, 479), 255, cv::FILLED);
  const float x[4] = {284, 308, 332, 356}, len[4] = {150, 175, 165, 135}, w = 12;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f end(x[i], palm.y - len[i] + w);
    cv::line(mask, cv::Point2f(x[i], palm.y), end, 255, static_cast<int>(2 * w), cv::LINE_8);
    cv::circle(mask, end, static_cast<int>(w), 255, cv::FILLED);
  }
  const cv::Point2f middle_tip(308, palm.y - 175);
  const HandContour c = largest_contour(mask);
  nodes::HandFeaturesParams p;
  const HandFeatures2D f = nodes::extract_hand_features(c.points, p, c.image_size);
  EXPECT_LT(f.thumb, 0);
  ASSERT_GE(f.middle, 0);
  EXPECT_LT(cv::norm(f.tips[f.middle] - middle_tip), 2.0) << f.tips[f.middle];
  p.closed_middle = false;
  EXPECT_LT(nodes::extract_hand_features(c.points, p, c.image_size).middle, 0);
}

TEST(HandFeatures, LabelRuleOnConstructedTips) {
  HandFeatures2D f;
  f.palm = {0, 0};
  // Four tips (the little finger missing): thumb apart on the right, middle the farthest.
  f.tips = {{-60, -150}, {-20, -180}, {25, -170}, {120, -60}};  // ring, middle, index, thumb
  nodes::label_thumb_middle(f);
  EXPECT_EQ(f.thumb, 3);
  EXPECT_EQ(f.middle, 1);
  f.tips = {{-60, -150}, {-20, -180}};
  nodes::label_thumb_middle(f);
  EXPECT_FALSE(f.labelled());  // fewer than three tips cannot be labelled
}

TEST(HandFeatures, EmptyContourGivesEmptyFeatures) {
  NodeRunner r("type: hand_features");
  r.step();
  EXPECT_TRUE(r.output("features").empty());
}

fs::path rig_dir(const synth::StereoRig& rig) {
  const fs::path d = fs::temp_directory_path() / "handflow-stereo-test";
  fs::create_directories(d);
  synth::write_stereo_rig(rig, (d / "rig.yml").string());
  return d;
}

TEST(StereoRectify, EqualsDirectRemapAndChecksItsInput) {
  const synth::StereoRig rig = synth::make_stereo_rig(60);
  const fs::path d = rig_dir(rig);
  cv::Mat img(480, 640, CV_8UC3);
  cv::RNG(3).fill(img, cv::RNG::UNIFORM, 0, 256);
  for (const std::string view : {"left", "right"}) {
    NodeRunner r("type: stereo_rectify\nparams: { calibration: rig.yml, view: " + view + " }");
    r.set_out_dir(d);  // the relative calibration is found under the run's output folder
    r.set("image", img);
    r.step();
    const bool left = view == "left";
    cv::Mat m1, m2, want;
    cv::initUndistortRectifyMap(left ? rig.M1 : rig.M2, left ? rig.D1 : rig.D2,
                                left ? rig.R1 : rig.R2, left ? rig.P1 : rig.P2, rig.size, CV_16SC2,
                                m1, m2);
    cv::remap(img, want, m1, m2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    EXPECT_EQ(cv::norm(r.output("image").get<cv::Mat>(), want, cv::NORM_INF), 0) << view;
    r.set("image", cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0)));
    EXPECT_THROW(r.step(), RuntimeError);
    r.set("image", cv::Mat(480, 640, CV_16UC1, cv::Scalar::all(0)));
    EXPECT_THROW(r.step(), RuntimeError);
  }
  NodeRunner missing("type: stereo_rectify\nparams: { calibration: /nonexistent/rig.yml }");
  missing.set("image", img);
  EXPECT_THROW(missing.step(), RuntimeError);
}

// BilinearRemap (the linear 8UC3 path) against cv::remap with the same fixed-point maps, on random
// images of odd sizes (odd runs: the single-pixel tail) and maps reaching outside the image
// (rotation + strong distortion: border pixels take the per-tap path): no difference at all.
TEST(StereoRectify, BilinearRemapEqualsCvRemapBitForBit) {
  cv::RNG rng(9);
  for (const cv::Size s :
       {cv::Size(640, 480), cv::Size(37, 23), cv::Size(3, 2), cv::Size(101, 7)}) {
    const cv::Matx33d K(0.9 * s.width, 0, s.width / 2.0, 0, 0.9 * s.width, s.height / 2.0, 0, 0, 1);
    const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.3, 0.1, 0.002, -0.001, 0.0);
    cv::Mat R;
    cv::Rodrigues(cv::Vec3d(0.02, -0.03, 0.05), R);
    cv::Mat m1, m2;
    cv::initUndistortRectifyMap(K, D, R, K, s, CV_16SC2, m1, m2);
    cv::Mat img(s, CV_8UC3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    cv::Mat want;
    cv::remap(img, want, m1, m2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    nodes::BilinearRemap r;
    r.build(m1, m2);
    cv::Mat got;
    r.apply(img, got);
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0) << s;
  }
}

// interpolation: nearest on a skin mask of the raw view = remap with the maps rounded to the
// nearest pixel (binary stays binary).
TEST(StereoRectify, NearestMaskEqualsRoundedRemap) {
  const synth::StereoRig rig = synth::make_stereo_rig(60);
  const fs::path d = rig_dir(rig);
  NodeRunner cam("type: synthetic_stereo\nparams: { sequence: palm_pose }");
  NodeRunner nearest(
      "type: stereo_rectify\nparams: { calibration: rig.yml, view: right, interpolation: "
      "nearest }");
  nearest.set_out_dir(d);
  cv::Mat mx, my;
  cv::initUndistortRectifyMap(rig.M2, rig.D2, rig.R2, rig.P2, rig.size, CV_32FC1, mx, my);
  nodes::SkinMaskParams sp;
  sp.cb_min = 108, sp.open_px = 13, sp.close_px = 9;
  for (int f = 0; f < 40; ++f) {
    cam.step();
    if (f % 10) continue;
    const cv::Mat& raw = cam.output("right").get<cv::Mat>();
    const cv::Mat raw_mask = nodes::skin_mask_ycbcr(raw, sp);
    nearest.set("image", raw_mask);
    nearest.step();
    const cv::Mat& got = nearest.output("image").get<cv::Mat>();
    ASSERT_EQ(got.type(), CV_8UC1);
    cv::Mat want(raw_mask.size(), CV_8UC1);
    for (int y = 0; y < want.rows; ++y)
      for (int x = 0; x < want.cols; ++x) {
        const int sx = cvRound(mx.at<float>(y, x)), sy = cvRound(my.at<float>(y, x));
        want.at<uchar>(y, x) =
            sx >= 0 && sy >= 0 && sx < raw.cols && sy < raw.rows ? raw_mask.at<uchar>(sy, sx) : 0;
      }
    EXPECT_EQ(cv::countNonZero(got != want), 0) << "frame " << f;
    EXPECT_EQ(cv::countNonZero((got != 0) & (got != 255)), 0);
  }
}

// A HandContour of one rectangle (what a previous frame's hand_contour gives the `track` inputs).
HandContour box_contour(cv::Rect r, cv::Size image) {
  HandContour c;
  c.points = {
      r.tl(), {r.x + r.width - 1, r.y}, r.br() - cv::Point(1, 1), {r.x, r.y + r.height - 1}};
  c.image_size = image;
  return c;
}

// track: the window (the previous hand's box + track_margin_px, clipped) holds the full
// rectification bit for bit and the rest is 0, for both views, both interpolations, windows inside
// the image and cut by its edges; a track from another image size (or none) = the whole view.
TEST(StereoRectify, TrackWindowEqualsTheFullRectificationInsideAndZeroOutside) {
  const synth::StereoRig rig = synth::make_stereo_rig(60);
  const fs::path d = rig_dir(rig);
  cv::Mat colour(480, 640, CV_8UC3), mask(480, 640, CV_8UC1);
  cv::RNG(5).fill(colour, cv::RNG::UNIFORM, 1, 256);  // no zero pixels inside the image
  cv::RNG(6).fill(mask, cv::RNG::UNIFORM, 0, 2);
  mask *= 255;
  const cv::Size size(640, 480);
  for (const std::string view : {"left", "right"})
    for (const std::string interp : {"linear", "nearest"}) {
      const std::string yaml =
          "type: stereo_rectify\nparams: { calibration: rig.yml, view: " + view +
          ", interpolation: " + interp + ", track_margin_px: 20 }";
      NodeRunner full(yaml), tracked(yaml);
      full.set_out_dir(d);
      tracked.set_out_dir(d);
      for (const cv::Mat& img : interp == "linear" ? std::vector<cv::Mat>{colour, mask}
                                                   : std::vector<cv::Mat>{mask, colour}) {
        full.set("image", img);
        full.step();
        const cv::Mat want = full.output("image").get<cv::Mat>().clone();
        for (const cv::Rect box : {cv::Rect(200, 150, 180, 220), cv::Rect(0, 0, 50, 40),
                                   cv::Rect(600, 400, 40, 80), cv::Rect(3, 100, 637, 17)}) {
          const cv::Rect win = cv::Rect(box.x - 20, box.y - 20, box.width + 40, box.height + 40) &
                               cv::Rect({0, 0}, size);
          tracked.set("image", img);
          tracked.set("track", box_contour(box, size));
          tracked.step();
          const cv::Mat& got = tracked.output("image").get<cv::Mat>();
          ASSERT_EQ(got.type(), img.type());
          const std::string what = view + " " + interp + " " + describe_mat(img);
          EXPECT_EQ(cv::norm(got(win), want(win), cv::NORM_INF), 0) << what << " " << box;
          cv::Mat outside = got.clone();
          outside(win).setTo(cv::Scalar::all(0));
          EXPECT_EQ(cv::norm(outside, cv::NORM_INF), 0) << what << " " << box;
          EXPECT_GT(cv::norm(got(win), cv::NORM_INF), 0) << what;
        }
        tracked.set("image", img);
        tracked.set("track", box_contour({10, 10, 50, 50}, {320, 240}));  // another image's hand
        tracked.step();
        EXPECT_EQ(cv::norm(tracked.output("image").get<cv::Mat>(), want, cv::NORM_INF), 0);
        tracked.set("image", img);
        tracked.step();  // no track: the whole view
        EXPECT_EQ(cv::norm(tracked.output("image").get<cv::Mat>(), want, cv::NORM_INF), 0);
      }
    }
}

TEST(TrackWindow, BoxPlusMarginClippedEmptyWithoutAHand) {
  const cv::Size size(640, 480);
  EXPECT_EQ(track_window(nullptr, 24, size), cv::Rect());
  HandContour none;
  none.image_size = size;
  EXPECT_EQ(track_window(&none, 24, size), cv::Rect());
  const HandContour c = box_contour({100, 200, 50, 60}, size);
  EXPECT_EQ(track_window(&c, 24, size), cv::Rect(76, 176, 98, 108));
  EXPECT_EQ(track_window(&c, 0, size), cv::Rect(100, 200, 50, 60));
  EXPECT_EQ(track_window(&c, 24, {320, 240}), cv::Rect());
  EXPECT_EQ(track_window(&c, 300, size), cv::Rect(0, 0, 450, 480));
  cv::Mat m(4, 5, CV_8UC3, cv::Scalar::all(7));
  zero_outside(m, {1, 1, 3, 2});
  EXPECT_EQ(cv::countNonZero(m.reshape(1)), 3 * 2 * 3);
  EXPECT_EQ(cv::countNonZero(m({1, 1, 3, 2}).clone().reshape(1) == 7), 3 * 2 * 3);
}

// WindowBuffers: every image it hands out is 0 outside its window, over a random walk of windows
// (overlapping, disjoint, the whole image, a single pixel) while random earlier images are still
// held (as packets downstream hold them: those are never handed out again until released, and
// their contents stay as written); buffers come back once released.
TEST(WindowBuffers, ZeroOutsideTheWindowAndNeverAnImageStillHeld) {
  WindowBuffers pool;
  cv::RNG rng(17);
  const cv::Size size(97, 61);
  std::vector<std::pair<cv::Mat, cv::Mat>> held;  // (image, its contents when written)
  for (int k = 0; k < 400; ++k) {
    cv::Rect w(rng.uniform(0, size.width), rng.uniform(0, size.height), 0, 0);
    w.width = rng.uniform(1, size.width - w.x + 1);
    w.height = rng.uniform(1, size.height - w.y + 1);
    if (k % 37 == 0) w = cv::Rect({0, 0}, size);
    if (k % 41 == 0) w = cv::Rect(size.width - 1, size.height - 1, 1, 1);
    const int type = k % 5 == 0 ? CV_8UC1 : CV_8UC3;
    cv::Mat m = pool.get(size, type, w);
    ASSERT_EQ(m.size(), size);
    ASSERT_EQ(m.type(), type);
    for (const auto& h : held) ASSERT_NE(h.first.data, m.data) << k;
    cv::Mat outside = m.clone();
    outside(w).setTo(cv::Scalar::all(0));
    ASSERT_EQ(cv::norm(outside, cv::NORM_INF), 0) << k << " " << w;
    rng.fill(m(w), cv::RNG::UNIFORM, 1, 256);  // the caller writes the whole window
    held.emplace_back(m, m.clone());
    while (held.size() > size_t(rng.uniform(0, 4)))
      held.erase(held.begin() + rng.uniform(0, int(held.size())));
    for (const auto& h : held) ASSERT_EQ(cv::norm(h.first, h.second, cv::NORM_INF), 0) << k;
  }
  // A released image comes back: the pool's own buffer, not a new allocation.
  held.clear();
  cv::Mat a = pool.get(size, CV_8UC3, {5, 5, 10, 10});
  const uint8_t* at = a.data;
  a.release();
  EXPECT_EQ(pool.get(size, CV_8UC3, {0, 0, 3, 3}).data, at);
}

HandFeatures2D features_at(cv::Point2d palm, cv::Point2d middle, cv::Point2d thumb) {
  HandFeatures2D f;
  f.palm = palm;
  f.tips = {thumb, middle};
  f.thumb = 0;
  f.middle = 1;
  f.palm_radius = 40;
  return f;
}

TEST(StereoTriangulate, KnownDisparityGivesKnownPoint) {
  const synth::StereoRig rig = synth::make_stereo_rig(60);
  const fs::path d = rig_dir(rig);
  const cv::Matx34d P1(rig.P1.ptr<double>()), P2(rig.P2.ptr<double>());
  const auto proj = [](const cv::Matx34d& P, cv::Point3d X) {
    const cv::Vec3d h = P * cv::Vec4d(X.x, X.y, X.z, 1);
    return cv::Point2d(h[0] / h[2], h[1] / h[2]);
  };
  const cv::Point3d O(10, 20, 350), X(15, -80, 345), A(70, -10, 355);
  NodeRunner r("type: stereo_triangulate\nparams: { calibration: rig.yml }");
  r.set_out_dir(d);
  r.set("left", features_at(proj(P1, O), proj(P1, X), proj(P1, A)));
  r.set("right", features_at(proj(P2, O), proj(P2, X), proj(P2, A)));
  r.step();
  const auto* p = r.get<HandFeatures3D>("points");
  ASSERT_NE(p, nullptr);
  // The features travel as float pixels: 1e-4 mm is their rounding, not the method's.
  EXPECT_LT(cv::norm(p->palm - O), 1e-4);
  EXPECT_LT(cv::norm(p->middle - X), 1e-4);
  EXPECT_LT(cv::norm(p->thumb - A), 1e-4);
  // The same as OpenCV's own use of Q.
  const cv::Point2f left_palm(proj(P1, O));
  std::vector<cv::Point3d> in{{left_palm.x, left_palm.y, p->disparity_palm}}, out;
  cv::perspectiveTransform(in, out, rig.Q);
  EXPECT_LT(cv::norm(out[0] - p->palm), 1e-4);
  // Eq. (2) with f, cx, cy, Tx written out: Z = f Tx / d.
  const double f = rig.P1.at<double>(0, 0), tx = -rig.P2.at<double>(0, 3) / f;
  EXPECT_NEAR(p->palm.z, f * tx / p->disparity_palm, 1e-6);

  // Rows that disagree (not the same epipolar line), a negative disparity, an unlabelled view,
  // a hand-sized check and empty inputs all give "no hand".
  const auto shifted = [&](cv::Point2d dp) {
    return features_at(proj(P2, O) + dp, proj(P2, X), proj(P2, A));
  };
  for (const HandFeatures2D& right : {shifted({0, 30}), shifted({500, 0})}) {
    r.set("left", features_at(proj(P1, O), proj(P1, X), proj(P1, A)));
    r.set("right", right);
    r.step();
    EXPECT_TRUE(r.output("points").empty());
  }
  HandFeatures2D unlabelled = features_at(proj(P2, O), proj(P2, X), proj(P2, A));
  unlabelled.thumb = -1;
  r.set("left", features_at(proj(P1, O), proj(P1, X), proj(P1, A)));
  r.set("right", unlabelled);
  r.step();
  EXPECT_TRUE(r.output("points").empty());
  r.step();
  EXPECT_TRUE(r.output("points").empty());
}

// image_point: mean. A textured plane at one disparity, the palm found 3 px right and 2 px low in
// the left view and 3 px left and 2 px high in the right one: the refined disparity is the true
// one, and the mean of the two views' features (the right one moved by it) is the true palm pixel,
// where the left feature alone keeps its error.
TEST(StereoTriangulate, MeanOfTheViewsAveragesOppositeFeatureErrors) {
  const synth::StereoRig rig = synth::make_stereo_rig(60);
  const fs::path d = rig_dir(rig);
  const cv::Matx34d P1(rig.P1.ptr<double>());
  cv::Mat left(480, 640, CV_8UC3), right;
  cv::RNG(31).fill(left, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(left, left, {5, 5}, 1.5);
  const double D = 40;  // right(x) = left(x + D)
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, -D, 0, 1, 0);
  cv::warpAffine(left, right, M, left.size(), cv::INTER_CUBIC);
  const cv::Point2d palm(300, 240), mid(320, 150), thumb(380, 250), err(3, 2), shift(D, 0);
  for (const std::string mode : {"left", "mean"}) {
    NodeRunner r(
        "type: stereo_triangulate\nparams: { calibration: rig.yml, refine_px: 6, min_hand_mm: 0, "
        "max_hand_mm: 10000, image_point: " +
        mode + " }");
    r.set_out_dir(d);
    r.set("left", features_at(palm + err, mid, thumb));
    r.set("right", features_at(palm - shift - err, mid - shift, thumb - shift));
    r.set("left_image", left);
    r.set("right_image", right);
    r.step();
    const auto* p = r.get<HandFeatures3D>("points");
    ASSERT_NE(p, nullptr) << mode;
    EXPECT_NEAR(p->disparity_palm, D, 0.2) << mode;
    const cv::Vec3d h = P1 * cv::Vec4d(p->palm.x, p->palm.y, p->palm.z, 1);
    const cv::Point2d px(h[0] / h[2], h[1] / h[2]);
    EXPECT_LT(cv::norm(px - (mode == "mean" ? palm : palm + err)), 0.15) << mode << ' ' << px;
  }
}

// palm_channel: cr. A view pair whose grey-level texture and chroma texture move by different
// disparities (as a specular highlight and the skin under it): grey correlation follows the
// first, Cr the second.
TEST(StereoTriangulate, CrPatchFollowsTheChromaTextureNotTheGreyLevels) {
  const auto texture = [](uint64_t seed) {
    cv::Mat t(200, 300, CV_32F);
    cv::RNG(seed).fill(t, cv::RNG::UNIFORM, -1.0, 1.0);
    cv::GaussianBlur(t, t, {7, 7}, 2.0);
    return t;
  };
  const cv::Mat lum = texture(21), chroma = texture(22);
  const auto shifted = [](const cv::Mat& t, double d) {
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, -d, 0, 1, 0);
    cv::Mat out;
    cv::warpAffine(t, out, M, t.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    return out;
  };
  // Neutral luma (the same on B, G, R: Cr unchanged) plus R - Y varied at constant luma (G
  // compensates R: grey unchanged up to rounding).
  const auto compose = [](const cv::Mat& l, const cv::Mat& c) {
    cv::Mat bgr(l.size(), CV_8UC3);
    for (int y = 0; y < l.rows; ++y)
      for (int x = 0; x < l.cols; ++x) {
        const float n = 60 * l.at<float>(y, x), r = 40 * c.at<float>(y, x);
        bgr.at<cv::Vec3b>(y, x) = {cv::saturate_cast<uint8_t>(110 + n),
                                   cv::saturate_cast<uint8_t>(120 + n - r * 0.299f / 0.587f),
                                   cv::saturate_cast<uint8_t>(150 + n + r)};
      }
    return bgr;
  };
  const double d_lum = 36.0, d_chroma = 39.0;
  const cv::Mat left = compose(lum, chroma);
  const cv::Mat right = compose(shifted(lum, d_lum), shifted(chroma, d_chroma));
  const cv::Point2d p(150, 100);
  EXPECT_NEAR(nodes::refine_disparity(left, right, p, 37, 6, 15), d_lum, 0.3);
  EXPECT_NEAR(nodes::refine_disparity(left, right, p, 37, 6, 15, nodes::PatchChannel::cr), d_chroma,
              0.3);
}

// match_ccoeff_normed against cv::matchTemplate(TM_CCOEFF_NORMED) on random, smooth, flat and
// partly flat patches and strips (OpenCV's float DFT: scores equal to ~1e-5), and a flat template
// (all 1 in both).
TEST(StereoTriangulate, MatchCcoeffNormedEqualsMatchTemplate) {
  cv::RNG rng(21);
  for (int k = 0; k < 60; ++k) {
    const int th = rng.uniform(1, 20), tw = rng.uniform(1, 20);
    cv::Mat image(th + rng.uniform(0, 6), tw + rng.uniform(0, 30), CV_8UC1), templ(th, tw, CV_8UC1);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    rng.fill(templ, cv::RNG::UNIFORM, 0, 256);
    if (k % 3 == 1) {  // smooth, as a skin patch
      cv::GaussianBlur(image, image, {5, 5}, 2);
      cv::GaussianBlur(templ, templ, {5, 5}, 2);
    }
    if (k % 5 == 2) image(cv::Rect(0, 0, image.cols / 2, image.rows)).setTo(90);  // flat windows
    if (k % 7 == 3) templ.setTo(130);                                             // flat template
    cv::Mat want, got;
    cv::matchTemplate(image, templ, want, cv::TM_CCOEFF_NORMED);
    nodes::match_ccoeff_normed(image, templ, got);
    ASSERT_EQ(got.size(), want.size()) << k;
    ASSERT_EQ(got.type(), CV_32FC1);
    double err = 0;
    cv::minMaxLoc(cv::abs(got - want), nullptr, &err);
    EXPECT_LE(err, 1e-4) << k << " " << image.size() << " " << templ.size();
  }
}

TEST(StereoTriangulate, PatchRefinementRecoversAKnownShift) {
  cv::Mat left(200, 300, CV_8UC1);
  cv::RNG(11).fill(left, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(left, left, {5, 5}, 1.5);
  const double shift = 37.4;  // right(x) = left(x + shift): disparity 37.4
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, -shift, 0, 1, 0);
  cv::Mat right;
  cv::warpAffine(left, right, M, left.size(), cv::INTER_CUBIC);
  const double d = nodes::refine_disparity(left, right, {150, 100}, 33, 8, 15);
  EXPECT_NEAR(d, shift, 0.25);
  // Outside the image the feature disparity is kept.
  EXPECT_EQ(nodes::refine_disparity(left, right, {3, 100}, 33, 8, 15), 33);
  // A feature between pixels (sub-pixel palm centres and tips): the same disparity; the patch
  // sits on the nearest pixel, whose disparity it measures (the fraction must not be added).
  for (const double x : {150.4, 149.6, 150.49})
    EXPECT_NEAR(nodes::refine_disparity(left, right, {x, 100.3}, 33, 8, 15), shift, 0.25) << x;
  // Colour views (converted to grey only in the patch and strip) = their whole grey images.
  cv::Mat lc(200, 300, CV_8UC3), rc;
  cv::RNG(12).fill(lc, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(lc, lc, {5, 5}, 1.5);
  cv::warpAffine(lc, rc, M, lc.size(), cv::INTER_CUBIC);
  cv::Mat lg, rg;
  cv::cvtColor(lc, lg, cv::COLOR_BGR2GRAY);
  cv::cvtColor(rc, rg, cv::COLOR_BGR2GRAY);
  for (const cv::Point2d p : {cv::Point2d(150, 100), cv::Point2d(60.4, 30.6), cv::Point2d(3, 9)})
    EXPECT_EQ(nodes::refine_disparity(lc, rc, p, 33, 8, 15),
              nodes::refine_disparity(lg, rg, p, 33, 8, 15))
        << p;
}

// right_raw (the raw right view, rectified here only in the rows the patches use) gives exactly
// what right_image (the whole rectified view) gives; a raw view of the wrong size is an error.
TEST(StereoTriangulate, RawRightViewEqualsRectifiedRightImage) {
  const synth::StereoRig rig = synth::make_stereo_rig(60);
  const fs::path d = rig_dir(rig);
  NodeRunner cam("type: synthetic_stereo\nparams: { sequence: palm_pose }");
  cam.step();
  const cv::Mat raw_l = cam.output("left").get<cv::Mat>().clone();
  const cv::Mat raw_r = cam.output("right").get<cv::Mat>().clone();
  cv::Mat m1, m2, rect_l, rect_r;
  cv::initUndistortRectifyMap(rig.M1, rig.D1, rig.R1, rig.P1, rig.size, CV_16SC2, m1, m2);
  cv::remap(raw_l, rect_l, m1, m2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::initUndistortRectifyMap(rig.M2, rig.D2, rig.R2, rig.P2, rig.size, CV_16SC2, m1, m2);
  cv::remap(raw_r, rect_r, m1, m2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  // Both palm channels: grey bands, or colour bands for the Cr palm patch.
  for (const std::string channel : {"grey", "cr"}) {
    // Feature positions on textured image areas: the refinement then moves them (the Cr palm
    // patch on coloured book spines, where Cr has texture too).
    const cv::Point2d palm = channel == "cr" ? cv::Point2d(450, 150) : cv::Point2d(300, 250);
    const HandFeatures2D l = features_at(palm, {310, 150}, {380, 260});
    const HandFeatures2D r = features_at(palm + cv::Point2d(-30, 1), {281, 150}, {349, 259});
    const std::string cfg =
        "type: stereo_triangulate\nparams: { calibration: rig.yml, refine_px: 6, min_hand_mm: 0, "
        "max_hand_mm: 10000, palm_channel: " +
        channel + " }";
    NodeRunner a(cfg), b(cfg);
    a.set_out_dir(d);
    b.set_out_dir(d);
    a.set("left", l);
    a.set("right", r);
    a.set("left_image", rect_l);
    a.set("right_image", rect_r);
    a.step();
    b.set("left", l);
    b.set("right", r);
    b.set("left_image", rect_l);
    b.set("right_raw", raw_r);
    b.step();
    const auto* pa = a.get<HandFeatures3D>("points");
    const auto* pb = b.get<HandFeatures3D>("points");
    ASSERT_NE(pa, nullptr) << channel;
    ASSERT_NE(pb, nullptr) << channel;
    EXPECT_EQ(pa->disparity_palm, pb->disparity_palm) << channel;
    EXPECT_EQ(pa->disparity_middle, pb->disparity_middle) << channel;
    EXPECT_EQ(pa->disparity_thumb, pb->disparity_thumb) << channel;
    EXPECT_EQ(cv::norm(pa->palm - pb->palm), 0) << channel;
    // The refinement did run (moved the palm's disparity off the features' own), so the rows
    // mattered.
    EXPECT_NE(pa->disparity_palm, 30) << channel;
  }
  const std::string cfg =
      "type: stereo_triangulate\nparams: { calibration: rig.yml, refine_px: 6, min_hand_mm: 0, "
      "max_hand_mm: 10000 }";
  NodeRunner b(cfg);
  b.set_out_dir(d);
  b.set("left", features_at({300, 250}, {310, 150}, {380, 260}));
  b.set("right", features_at({270, 251}, {281, 150}, {349, 259}));
  b.set("left_image", rect_l);
  b.set("right_raw", cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_THROW(b.step(), RuntimeError);
}

// The outer contours (every pixel) of 1-5 filled ellipses and lines 1-3 px wide in 160 x 160 (a
// contour traces a 1-px line out and back: points it passes twice).
std::vector<std::vector<cv::Point>> random_blob_contours(cv::RNG& rng) {
  cv::Mat m = cv::Mat::zeros(160, 160, CV_8UC1);
  for (int k = rng.uniform(1, 6); k > 0; --k) {
    const cv::Point a(rng.uniform(10, 150), rng.uniform(10, 150));
    if (rng.uniform(0, 2) != 0)
      cv::ellipse(m, a, {rng.uniform(1, 40), rng.uniform(1, 40)}, rng.uniform(0, 180), 0, 360, 255,
                  cv::FILLED);
    else
      cv::line(m, a, {rng.uniform(0, 160), rng.uniform(0, 160)}, 255, rng.uniform(1, 4));
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  return contours;
}

// contour_hull against cv::convexHull on the contours of random blobs and thin lines (1-px
// spurs: points the contour passes twice): always the same hull points; the same indices where no
// point repeats (a repeated point's index is cv::convexHull's sort's choice).
TEST(Convexity, ContourHullHasTheHullPointsOfCvConvexHull) {
  cv::RNG rng(17);
  int compared = 0, unique = 0;
  for (int it = 0; it < 400; ++it) {
    const auto contours = random_blob_contours(rng);
    for (const auto& c : contours) {
      if (c.size() < 4) continue;
      std::vector<int> want;
      cv::convexHull(c, want, false, false);
      std::sort(want.begin(), want.end());
      const std::vector<int> got = nodes::contour_hull(c);
      ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
      const auto points = [&](const std::vector<int>& idx) {
        std::set<std::pair<int, int>> s;
        for (int i : idx) s.insert({c[i].x, c[i].y});
        return s;
      };
      ASSERT_EQ(points(got), points(want)) << "contour of " << c.size() << " points";
      ASSERT_EQ(got.size(), want.size());
      std::set<std::pair<int, int>> seen;
      bool repeats = false;
      for (const cv::Point& p : c) repeats |= !seen.insert({p.x, p.y}).second;
      if (!repeats) {
        EXPECT_EQ(got, want);
        ++unique;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(unique, 200);
}

// straight_runs_joined: fillPoly of the corners = fillPoly of the whole chain, on the contours of
// random blobs and lines (spurs traced out and back) and on open pieces of them closed by a chord
// (hand_features' notches).
TEST(HandFeatures, StraightRunsJoinedFillTheSamePixels) {
  cv::RNG rng(23);
  int compared = 0;
  size_t before = 0, after = 0;
  for (int it = 0; it < 300; ++it) {
    const auto contours = random_blob_contours(rng);
    for (const auto& c : contours) {
      std::vector<std::vector<cv::Point>> polys{c};
      if (c.size() > 10) {  // a piece: from one index to another, closed by the chord
        const int a = rng.uniform(0, static_cast<int>(c.size()));
        const int len = rng.uniform(3, static_cast<int>(c.size()));
        std::vector<cv::Point> piece;
        for (int i = 0; i < len; ++i) piece.push_back(c[(a + i) % c.size()]);
        polys.push_back(piece);
      }
      for (const auto& poly : polys) {
        std::vector<cv::Point> corners;
        nodes::straight_runs_joined(poly, corners);
        cv::Mat want = cv::Mat::zeros(160, 160, CV_8UC1), got = want.clone();
        cv::fillPoly(want, std::vector<std::vector<cv::Point>>{poly}, 255);
        cv::fillPoly(got, std::vector<std::vector<cv::Point>>{corners}, 255);
        ASSERT_EQ(cv::countNonZero(got != want), 0) << poly.size() << " points";
        before += poly.size(), after += corners.size();
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_LT(after * 10, before * 6);  // it does join runs (about half the points of round blobs)
}

}  // namespace
}  // namespace hf
