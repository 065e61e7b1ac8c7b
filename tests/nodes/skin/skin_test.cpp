#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/skin/bit_image.hpp"
#include "nodes/skin/convexity.hpp"
#include "nodes/skin/skin_adapt.hpp"
#include "nodes/skin/skin_mask.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "tests/common/contours.hpp"

namespace hf {
namespace {

// Eq. (1) evaluated by hand, pixel by pixel, from OpenCV's YCrCb conversion.
TEST(SkinMask, EqualsEquationOneWithoutCleanUp) {
  cv::Mat img(64, 64, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  NodeRunner r("type: skin_mask\nparams: { open_px: 0, close_px: 0 }");
  r.set("image", img);
  r.step();
  const cv::Mat& mask = r.output("mask").get<cv::Mat>();
  ASSERT_EQ(mask.type(), CV_8UC1);
  cv::Mat ycrcb;
  cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
  int skin = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = ycrcb.at<cv::Vec3b>(y, x);
      const bool want = p[2] >= 77 && p[2] <= 127 && p[1] >= 133 && p[1] <= 173;
      skin += want;
      ASSERT_EQ(mask.at<uchar>(y, x), want ? 255 : 0) << x << "," << y;
    }
  EXPECT_GT(skin, 0);  // the random image does contain skin-coloured pixels
}

TEST(SkinMask, ParametersMoveTheThresholdAndCleanUpRemovesSpecks) {
  cv::Mat img(100, 100, CV_8UC3, cv::Scalar(200, 120, 60));  // blue-ish background: not skin
  cv::rectangle(img, {30, 30, 40, 40}, cv::Scalar(120, 150, 210), cv::FILLED);  // a skin tone
  img.at<cv::Vec3b>(5, 5) = cv::Vec3b(120, 150, 210);                           // a one-pixel speck
  NodeRunner r("type: skin_mask\nparams: { open_px: 3, close_px: 3 }");
  r.set("image", img);
  r.step();
  const cv::Mat& m = r.output("mask").get<cv::Mat>();
  EXPECT_EQ(m.at<uchar>(50, 50), 255);
  EXPECT_EQ(m.at<uchar>(5, 5), 0);
  EXPECT_EQ(m.at<uchar>(10, 90), 0);

  cv::Mat ycrcb;
  cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
  const int cr = ycrcb.at<cv::Vec3b>(50, 50)[1];
  NodeRunner tight("type: skin_mask\nparams: { cr_min: " + std::to_string(cr + 1) + " }");
  tight.set("image", img);
  tight.step();
  EXPECT_EQ(tight.output("mask").get<cv::Mat>().at<uchar>(50, 50), 0);
}

// The fused threshold against cvtColor + inRange on every 24-bit colour, for the paper's ranges,
// this graph's, ranges touching 0 and 255 (saturated Cb/Cr) and an empty one: no difference (the
// 4096-pixel rows also run the vector loops' tails: 4096 = 256 steps of 16).
TEST(SkinMask, FusedThresholdEqualsOpenCvOnEveryColour) {
  cv::Mat all(4096, 4096, CV_8UC3);
  for (int i = 0; i < (1 << 24); ++i) {
    uchar* p = all.ptr<uchar>() + 3 * static_cast<size_t>(i);
    p[0] = static_cast<uchar>(i & 255);
    p[1] = static_cast<uchar>((i >> 8) & 255);
    p[2] = static_cast<uchar>(i >> 16);
  }
  cv::Mat ycrcb;
  cv::cvtColor(all, ycrcb, cv::COLOR_BGR2YCrCb);
  const cv::Vec4i ranges[] = {{77, 127, 133, 173}, {108, 127, 133, 173}, {0, 255, 0, 255},
                              {0, 10, 245, 255},   {128, 128, 128, 128}, {200, 210, 20, 30}};
  for (const cv::Vec4i& r : ranges) {
    nodes::SkinMaskParams p;
    p.cb_min = r[0], p.cb_max = r[1], p.cr_min = r[2], p.cr_max = r[3];
    cv::Mat want;
    cv::inRange(ycrcb, cv::Scalar(0, r[2], r[0]), cv::Scalar(255, r[3], r[1]), want);
    for (bool wide : {true, false}) {  // AVX2 (where the CPU has it) and 128-bit code
      const cv::Mat got = nodes::skin_threshold_fused(all, p, wide);
      EXPECT_EQ(cv::countNonZero(got != want), 0) << r << " wide " << wide;
    }
  }
}

// The bit-packed opening/closing against morphologyEx: random masks of odd sizes (words cut
// mid-way, fewer than 64 columns, one row) and densities, odd and even kernels up to 51, and
// skin masks of synthetic-stereo frames; the whole node equals the opencv route.
TEST(SkinMask, BitPackedOpenCloseEqualsMorphologyEx) {
  cv::RNG rng(11);
  const cv::Size sizes[] = {{640, 480}, {67, 45}, {130, 1}, {1, 30}, {129, 64}, {200, 150}};
  const int kernels[][2] = {{13, 9}, {3, 7}, {0, 5}, {6, 0}, {51, 2}, {4, 25}, {1, 1}};
  for (const cv::Size s : sizes)
    for (double density : {0.3, 0.7, 0.95}) {
      cv::Mat noise(s, CV_32F), mask;
      rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
      cv::blur(noise, noise, {5, 5});  // blobs, not only salt and pepper
      mask = (noise < density * 0.6 + 0.2);
      for (const auto& k : kernels) {
        cv::Mat want = mask.clone();
        if (k[0] > 1)
          cv::morphologyEx(want, want, cv::MORPH_OPEN,
                           cv::getStructuringElement(cv::MORPH_ELLIPSE, {k[0], k[0]}));
        if (k[1] > 1)
          cv::morphologyEx(want, want, cv::MORPH_CLOSE,
                           cv::getStructuringElement(cv::MORPH_ELLIPSE, {k[1], k[1]}));
        const cv::Mat got = nodes::binary_open_close(mask, k[0], k[1]);
        ASSERT_EQ(got.size(), s);
        EXPECT_EQ(cv::countNonZero(got != want), 0)
            << s << " density " << density << " kernels " << k[0] << "," << k[1];
      }
    }
  NodeRunner cam("type: synthetic_stereo\nparams: { sequence: palm_pose }");
  for (int f = 0; f < 3; ++f) {
    cam.step();
    for (const char* view : {"left", "right"}) {
      const cv::Mat& img = cam.output(view).get<cv::Mat>();
      nodes::SkinMaskParams fused, plain;
      fused.cb_min = plain.cb_min = 108;
      fused.open_px = plain.open_px = 13;
      fused.close_px = plain.close_px = 9;
      plain.route = "opencv";
      const cv::Mat a = nodes::skin_mask_ycbcr(img, fused), b = nodes::skin_mask_ycbcr(img, plain);
      EXPECT_GT(cv::countNonZero(b), 1000);
      EXPECT_EQ(cv::countNonZero(a != b), 0) << "frame " << f << " " << view;
    }
  }
}

// An 8UC1 input is a thresholded mask: the node applies the clean-up alone, by either route,
// and the result equals eq. (1) + clean-up on the colour image the mask was thresholded from.
TEST(SkinMask, MaskInputGetsTheCleanUpOnly) {
  NodeRunner cam("type: synthetic_stereo\nparams: { sequence: palm_pose }");
  cam.step();
  const cv::Mat& img = cam.output("left").get<cv::Mat>();
  nodes::SkinMaskParams th;
  th.cb_min = 108, th.open_px = 0, th.close_px = 0;
  const cv::Mat raw = nodes::skin_mask_ycbcr(img, th);
  for (const std::string route : {"fused", "opencv"}) {
    NodeRunner whole(
        "type: skin_mask\nparams: { cb_min: 108, open_px: 11, close_px: 5, route: " + route + " }");
    whole.set("image", img);
    whole.step();
    NodeRunner clean("type: skin_mask\nparams: { open_px: 11, close_px: 5, route: " + route + " }");
    clean.set("image", raw);
    clean.step();
    const cv::Mat& a = whole.output("mask").get<cv::Mat>();
    const cv::Mat& b = clean.output("mask").get<cv::Mat>();
    ASSERT_EQ(b.type(), CV_8UC1);
    EXPECT_GT(cv::countNonZero(a), 1000);
    EXPECT_EQ(cv::countNonZero(a != b), 0) << route;
    EXPECT_LT(cv::countNonZero(b), cv::countNonZero(raw)) << "the opening removed specks";
  }
}

TEST(SkinMask, WrongTypeEmptyInputAndBadRange) {
  NodeRunner r("type: skin_mask");
  EXPECT_THROW(r.step(), RuntimeError);
  r.set("image", cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)));
  EXPECT_THROW(r.step(), RuntimeError);
  r.set("image", cv::Mat(10, 10, CV_8UC4, cv::Scalar(0)));
  EXPECT_THROW(r.step(), RuntimeError);
  EXPECT_ANY_THROW(NodeRunner("type: skin_mask\nparams: { cb_min: 130, cb_max: 120 }"));
}

// A hand-like silhouette: a palm disk with four long spread fingers (three deep gaps and two
// at the sides), and a big disk without gaps.
cv::Mat hand_and_disk(bool with_disk) {
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  const cv::Point palm(200, 300);
  cv::circle(m, palm, 50, 255, cv::FILLED);
  for (int i = 0; i < 4; ++i) {
    const double a = (-125 + 23 * i) * CV_PI / 180;
    const cv::Point tip =
        palm + cv::Point(static_cast<int>(105 * std::cos(a)), static_cast<int>(105 * std::sin(a)));
    cv::line(m, palm, tip, 255, 20);
  }
  if (with_disk) cv::circle(m, {480, 250}, 140, 255, cv::FILLED);
  return m;
}

TEST(HandContour, SizeGatesLargestPerimeterAndFingerDefects) {
  NodeRunner small("type: hand_contour");
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::circle(m, {100, 100}, 12, 255, cv::FILLED);  // perimeter ~75 < 100: no hand
  small.set("mask", m);
  small.step();
  EXPECT_TRUE(small.output("contour").empty());

  NodeRunner largest("type: hand_contour\nparams: { select: largest_perimeter }");
  largest.set("mask", hand_and_disk(true));
  largest.step();
  const auto* c = largest.get<HandContour>("contour");
  ASSERT_NE(c, nullptr);
  EXPECT_GT(cv::boundingRect(c->points).x, 320);  // the disk (perimeter ~880) wins
  EXPECT_NEAR(c->perimeter, cv::arcLength(c->points, true), 1e-9);
  EXPECT_NEAR(cv::boundingRect(c->points).width, 281, 2);

  NodeRunner fingers("type: hand_contour\nparams: { select: finger_defects }");
  fingers.set("mask", hand_and_disk(true));
  fingers.step();
  const auto* h = fingers.get<HandContour>("contour");
  ASSERT_NE(h, nullptr);
  EXPECT_LT(cv::boundingRect(h->points).x, 200);  // the hand, though its perimeter is smaller
  EXPECT_LT(h->perimeter, c->perimeter);
  EXPECT_GE(h->finger_defects, 3);
  EXPECT_NEAR(h->area, cv::contourArea(h->points), 1e-9);
  // Both rules hand on the chosen contour's hull: convexity()'s own.
  for (const HandContour* k : {c, h}) {
    const nodes::Convexity want = nodes::convexity(k->points, 20);
    EXPECT_EQ(k->hull, want.hull);
    EXPECT_FALSE(k->hull.empty());
  }

  NodeRunner only_disk("type: hand_contour\nparams: { select: finger_defects }");
  cv::Mat disk = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::circle(disk, {320, 240}, 100, 255, cv::FILLED);
  only_disk.set("mask", disk);
  only_disk.step();
  EXPECT_TRUE(only_disk.output("contour").empty());
}

TEST(HandContour, LargestAreaPrefersTheBlobOverALongThinStreak) {
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::rectangle(m, {20, 0, 24, 480}, 255, cv::FILLED);  // perimeter ~1000, area ~11500
  cv::circle(m, {400, 300}, 80, 255, cv::FILLED);       // perimeter ~500, area ~20000
  NodeRunner by_perimeter("type: hand_contour");
  by_perimeter.set("mask", m);
  by_perimeter.step();
  ASSERT_NE(by_perimeter.get<HandContour>("contour"), nullptr);
  EXPECT_LT(cv::boundingRect(by_perimeter.get<HandContour>("contour")->points).x, 100);
  NodeRunner by_area("type: hand_contour\nparams: { select: largest_area }");
  by_area.set("mask", m);
  by_area.step();
  const auto* c = by_area.get<HandContour>("contour");
  ASSERT_NE(c, nullptr);
  EXPECT_GT(cv::boundingRect(c->points).x, 300);
  EXPECT_NEAR(c->area, cv::contourArea(c->points), 1e-9);
}

// track: with the previous frame's hand as the window, the hand's contour is the same as on the
// whole mask, and a larger blob outside the window (which largest_perimeter takes otherwise) is
// not seen; a hand partly outside the window is cut at its edge; no track = the whole mask.
TEST(HandContour, TrackWindowKeepsTheHandAndIgnoresBlobsOutside) {
  const cv::Mat m = hand_and_disk(true);
  const cv::Mat hand_only = hand_and_disk(false);
  NodeRunner whole("type: hand_contour");
  whole.set("mask", hand_only);
  whole.step();
  const HandContour hand = *whole.get<HandContour>("contour");
  NodeRunner tracked("type: hand_contour\nparams: { track_margin_px: 24 }");
  tracked.set("mask", m);
  tracked.set("track", hand);
  tracked.step();
  const auto* got = tracked.get<HandContour>("contour");
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(got->points, hand.points);
  EXPECT_EQ(got->hull, hand.hull);
  EXPECT_EQ(got->image_size, m.size());
  // The hand moved 40 px right: the part beyond the window's edge is cut off.
  cv::Mat moved;
  cv::warpAffine(hand_only, moved, cv::Matx23d(1, 0, 40, 0, 1, 0), hand_only.size());
  tracked.set("mask", moved);
  tracked.set("track", hand);
  tracked.step();
  got = tracked.get<HandContour>("contour");
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(cv::boundingRect(got->points).br().x,
            track_window(&hand, 24, m.size()).br().x);  // the window's right edge
  tracked.set("mask", m);
  tracked.step();  // no track: the disk wins again
  EXPECT_GT(cv::boundingRect(tracked.get<HandContour>("contour")->points).x, 320);
}

// track: the mask is the whole-image mask inside the window, away from its edges by the clean-up's
// reach (open + close kernels), and 0 outside.
TEST(SkinMask, TrackWindowEqualsTheWholeMaskInsideAndZeroOutside) {
  NodeRunner cam("type: synthetic_stereo\nparams: { sequence: palm_pose }");
  const std::string yaml =
      "type: skin_mask\nparams: { cb_min: 108, open_px: 11, close_px: 5, track_margin_px: 30 }";
  NodeRunner whole(yaml), tracked(yaml);
  for (int f = 0; f < 30; ++f) {
    cam.step();
    if (f % 10) continue;
    const cv::Mat& img = cam.output("left").get<cv::Mat>();
    whole.set("image", img);
    whole.step();
    const cv::Mat want = whole.output("mask").get<cv::Mat>().clone();
    const HandContour hand = largest_contour(want);
    ASSERT_FALSE(hand.points.empty()) << "frame " << f;
    const cv::Rect win = track_window(&hand, 30, img.size());
    tracked.set("image", img);
    tracked.set("track", hand);
    tracked.step();
    const cv::Mat& got = tracked.output("mask").get<cv::Mat>();
    ASSERT_EQ(got.size(), want.size());
    const cv::Rect all({0, 0}, img.size());
    const int reach = 11 + 5;
    const cv::Rect inner(win.x + (win.x > 0 ? reach : 0), win.y + (win.y > 0 ? reach : 0), 0, 0);
    const cv::Point br(win.br().x - (win.br().x < all.width ? reach : 0),
                       win.br().y - (win.br().y < all.height ? reach : 0));
    const cv::Rect core(inner.tl(), br);
    EXPECT_EQ(cv::countNonZero(got(core) != want(core)), 0) << "frame " << f;
    cv::Mat outside = got.clone();
    outside(win).setTo(0);
    EXPECT_EQ(cv::countNonZero(outside), 0) << "frame " << f;
    // The hand itself (the window's reason) is all there.
    cv::Mat hand_px = cv::Mat::zeros(img.size(), CV_8UC1);
    cv::drawContours(hand_px, std::vector<std::vector<cv::Point>>{hand.points}, 0, 255, cv::FILLED);
    EXPECT_EQ(cv::countNonZero(hand_px & want & ~got), 0) << "frame " << f;
  }
}

// adapt: a highlight on the hand whose Cb is below cb_min is skin once the previous hand (whose
// filled contour holds the highlight) says so, while the desk, inside the loose box but outside
// the hand, stays out; without track, or with adapt off, eq. (1) alone.
TEST(SkinMask, AdaptTakesTheHandsOwnColoursButNotTheDesk) {
  const auto bgr = [](int y, int cr, int cb) {
    cv::Mat px(1, 1, CV_8UC3, cv::Scalar(y, cr, cb));
    cv::cvtColor(px, px, cv::COLOR_YCrCb2BGR);
    return cv::Scalar(px.at<cv::Vec3b>(0, 0));
  };
  cv::Mat img(160, 160, CV_8UC3, bgr(110, 142, 92));              // the desk: Cb below 108
  cv::circle(img, {80, 80}, 35, bgr(140, 150, 116), cv::FILLED);  // skin by eq. (1)
  cv::circle(img, {80, 80}, 12, bgr(200, 146, 100), cv::FILLED);  // a highlight: Cb below 108
  cv::Mat ycrcb;
  cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
  ASSERT_LT(ycrcb.at<cv::Vec3b>(80, 80)[2], 108);
  ASSERT_LT(ycrcb.at<cv::Vec3b>(5, 5)[2], 108);
  ASSERT_GE(ycrcb.at<cv::Vec3b>(80, 110)[2], 108);
  cv::Mat disc = cv::Mat::zeros(img.size(), CV_8UC1);
  cv::circle(disc, {80, 80}, 35, 255, cv::FILLED);
  const HandContour hand = largest_contour(disc);
  for (const std::string route : {"fused", "opencv"}) {
    const std::string yaml =
        "type: skin_mask\nparams: { cb_min: 108, open_px: 0, close_px: 0, "
        "route: " +
        route + ", adapt: ";
    NodeRunner on(yaml + "true }"), off(yaml + "false }");
    on.set("image", img);
    on.set("track", hand);
    on.step();
    const cv::Mat& m = on.output("mask").get<cv::Mat>();
    EXPECT_EQ(m.at<uchar>(80, 80), 255) << route;        // the highlight
    EXPECT_EQ(m.at<uchar>(80, 110), 255) << route;       // eq. (1) skin
    EXPECT_EQ(cv::countNonZero(m & ~disc), 0) << route;  // no desk
    EXPECT_EQ(cv::countNonZero(m), cv::countNonZero(disc)) << route;
    off.set("image", img);
    off.set("track", hand);
    off.step();
    EXPECT_EQ(off.output("mask").get<cv::Mat>().at<uchar>(80, 80), 0) << route;
    on.set("image", img);  // no track: no model
    on.step();
    EXPECT_EQ(on.output("mask").get<cv::Mat>().at<uchar>(80, 80), 0) << route;
  }
  EXPECT_ANY_THROW(NodeRunner("type: skin_mask\nparams: { adapt_cb_min: 140 }"));
}

// skin_threshold_chroma's plane against cvtColor on every 24-bit colour (and on random images of
// odd widths, one narrower than an AVX2 step, for the rows' ends), by both the AVX2 and the 128-bit
// code: Cr << 8 | Cb exactly, and the mask is inRange's on the conversion.
TEST(SkinMask, ChromaPlaneEqualsCvtColorOnEveryColour) {
  cv::Mat all(4096, 4096, CV_8UC3), odd(45, 67, CV_8UC3), narrow(29, 13, CV_8UC3);
  for (int i = 0; i < (1 << 24); ++i) {
    uchar* p = all.ptr<uchar>() + 3 * static_cast<size_t>(i);
    p[0] = static_cast<uchar>(i & 255);
    p[1] = static_cast<uchar>((i >> 8) & 255);
    p[2] = static_cast<uchar>(i >> 16);
  }
  cv::RNG rng(5);
  rng.fill(odd, cv::RNG::UNIFORM, 0, 256);
  rng.fill(narrow, cv::RNG::UNIFORM, 0, 256);
  nodes::SkinMaskParams p;
  p.cb_min = 108;
  for (const cv::Mat& img : {all, odd, narrow}) {
    cv::Mat ycrcb, want_mask;
    cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
    cv::inRange(ycrcb, cv::Scalar(0, p.cr_min, p.cb_min), cv::Scalar(255, p.cr_max, p.cb_max),
                want_mask);
    cv::Mat want(img.size(), CV_16UC1);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b v = ycrcb.at<cv::Vec3b>(y, x);
        want.at<uint16_t>(y, x) = static_cast<uint16_t>(v[1] << 8 | v[2]);
      }
    for (bool wide : {true, false}) {
      cv::Mat chroma;
      const cv::Mat mask = nodes::skin_threshold_chroma(img, p, chroma, wide);
      ASSERT_EQ(chroma.type(), CV_16UC1);
      EXPECT_EQ(cv::countNonZero(chroma != want), 0) << img.size() << " wide " << wide;
      EXPECT_EQ(cv::countNonZero(mask != want_mask), 0) << img.size() << " wide " << wide;
    }
  }
}

// adapt written out plainly from cvtColor, as the header describes it: eq. (1) on the conversion,
// plus the pixels in the loose box whose (Cr, Cb) bin the hand's sample (its contour, filled at
// half resolution and eroded) outweighs the background's (outside the dilated fill) in; no
// clean-up.
cv::Mat adapt_reference(const cv::Mat& bgr, const std::vector<cv::Point>& hand,
                        const nodes::SkinMaskParams& p) {
  cv::Mat ycrcb, mask;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
  cv::inRange(ycrcb, cv::Scalar(0, p.cr_min, p.cb_min), cv::Scalar(255, p.cr_max, p.cb_max), mask);
  const cv::Size half((bgr.cols + 1) / 2, (bgr.rows + 1) / 2);
  std::vector<cv::Point> small;
  for (const cv::Point& q : hand)
    if (small.empty() || small.back() != cv::Point(q.x / 2, q.y / 2))
      small.emplace_back(q.x / 2, q.y / 2);
  cv::Mat fill = cv::Mat::zeros(half, CV_8UC1), inner, outer;
  cv::fillPoly(fill, std::vector<std::vector<cv::Point>>{small}, 255);
  const int ri = (p.adapt_inner_px + 1) / 2, ro = (p.adapt_outer_px + 1) / 2;
  cv::erode(fill, inner, cv::getStructuringElement(cv::MORPH_RECT, {2 * ri + 1, 2 * ri + 1}));
  cv::dilate(fill, outer, cv::getStructuringElement(cv::MORPH_RECT, {2 * ro + 1, 2 * ro + 1}));
  const int bins = 255 / p.adapt_bin + 1;
  const auto bin = [&](const cv::Vec3b& v) {
    return v[1] / p.adapt_bin * bins + v[2] / p.adapt_bin;
  };
  std::vector<int> hand_h(bins * bins, 0), back_h(bins * bins, 0);
  int hand_n = 0, back_n = 0;
  for (int y = 0; y < half.height; ++y)
    for (int x = 0; x < half.width; ++x) {
      const int k = bin(ycrcb.at<cv::Vec3b>(2 * y, 2 * x));
      if (inner.at<uchar>(y, x)) ++hand_h[k], ++hand_n;
      if (!outer.at<uchar>(y, x)) ++back_h[k], ++back_n;
    }
  if (hand_n < 25 || back_n < 25) return mask;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b v = ycrcb.at<cv::Vec3b>(y, x);
      if (v[1] < p.adapt_cr_min || v[1] > p.cr_max || v[2] < p.adapt_cb_min ||
          v[2] > p.adapt_cb_max)
        continue;
      const int k = bin(v);
      const double a = static_cast<double>(hand_h[k]) / hand_n,
                   b = static_cast<double>(back_h[k]) / back_n;
      if (hand_h[k] > 0 && a >= p.adapt_ratio * (a + b)) mask.at<uchar>(y, x) = 255;
    }
  return mask;
}

// adapt's samples (its own fill of unit-step chains, the bit-packed erosion and dilation) against
// cv::fillPoly, cv::erode and cv::dilate on the contour as given: contours of random blobs (chains
// of unit steps) in windows of odd and even sizes, random closed walks of unit steps (crossing
// themselves); and, for fillPoly's own path, a blob's contour shifted partly to negative
// coordinates, polygons of longer steps often leaving the window, polygons with long edges; 1 x 1
// kernels (the fill itself) and larger ones.
TEST(SkinMask, AdaptSamplesEqualFillPolyErodeDilate) {
  cv::RNG rng(9);
  int checked = 0;
  for (int i = 0; i < 60; ++i) {
    const cv::Size win(rng.uniform(20, 400), rng.uniform(20, 300));
    std::vector<std::vector<cv::Point>> shapes;
    cv::Mat noise(win, CV_32F), blobs;
    rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(noise, noise, {0, 0}, 1 + i % 7);
    cv::threshold(noise, blobs, 0.5, 255, cv::THRESH_BINARY);
    blobs.convertTo(blobs, CV_8U);
    std::vector<std::vector<cv::Point>> found;
    cv::findContours(blobs, found, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    for (size_t k = 0; k < found.size() && k < 3; ++k) shapes.push_back(found[k]);
    if (!found.empty()) {
      shapes.push_back(found[0]);
      for (cv::Point& q : shapes.back()) q -= cv::Point(win.width / 3, 7);
    }
    for (int j = 0; j < 5; ++j) {
      std::vector<cv::Point> runs{{win.width / 2, win.height / 2}};
      for (int k = 0; k < 12; ++k) {
        const cv::Point v(rng.uniform(-3, 4), rng.uniform(-3, 4));
        for (int n = rng.uniform(2, 6); n > 0; --n) runs.push_back(runs.back() + 2 * v);
      }
      shapes.push_back(runs);
    }
    for (int j = 0; j < 5; ++j) {  // random closed walks of unit steps (self-crossing)
      const cv::Point start(rng.uniform(0, win.width), rng.uniform(0, win.height));
      std::vector<cv::Point> walk{start};
      const auto clamp = [&](cv::Point q) {
        return cv::Point(std::clamp(q.x, 0, win.width - 1), std::clamp(q.y, 0, win.height - 1));
      };
      for (int k = rng.uniform(3, 400); k > 0; --k)
        walk.push_back(clamp(walk.back() + 2 * cv::Point(rng.uniform(-1, 2), rng.uniform(-1, 2))));
      while (std::abs(walk.back().x - start.x) > 2 || std::abs(walk.back().y - start.y) > 2) {
        const cv::Point d = start - walk.back();
        walk.push_back(walk.back() + 2 * cv::Point((d.x > 0) - (d.x < 0), (d.y > 0) - (d.y < 0)));
      }
      shapes.push_back(walk);
    }
    shapes.emplace_back();
    for (int k = 0; k < 7; ++k)
      shapes.back().emplace_back(rng.uniform(-20, win.width + 20),
                                 rng.uniform(-20, win.height + 20));
    const cv::Size half((win.width + 1) / 2, (win.height + 1) / 2);
    for (const auto& hand : shapes) {
      std::vector<cv::Point> small;
      for (const cv::Point& q : hand) small.emplace_back(q.x / 2, q.y / 2);
      cv::Mat fill = cv::Mat::zeros(half, CV_8UC1);
      cv::fillPoly(fill, std::vector<std::vector<cv::Point>>{small}, 255);
      for (int sized = 0; sized < 2; ++sized) {
        nodes::SkinMaskParams p;
        p.adapt_inner_px = sized * (i % 9), p.adapt_outer_px = sized * ((i * 5) % 13);
        const int ri = (p.adapt_inner_px + 1) / 2, ro = (p.adapt_outer_px + 1) / 2;
        cv::Mat want_in, want_out, got_in, got_out;
        cv::erode(fill, want_in,
                  cv::getStructuringElement(cv::MORPH_RECT, {2 * ri + 1, 2 * ri + 1}));
        cv::dilate(fill, want_out,
                   cv::getStructuringElement(cv::MORPH_RECT, {2 * ro + 1, 2 * ro + 1}));
        nodes::skin_adapt_samples(win, hand, p, got_in, got_out);
        ASSERT_EQ(got_in.size(), half);
        ASSERT_EQ(cv::countNonZero(got_in != want_in), 0) << win << " shape " << checked;
        ASSERT_EQ(cv::countNonZero(got_out != want_out), 0) << win << " shape " << checked;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

// adapt (threshold + chroma in one pass, the decision on the chroma plane) against the plain
// reference, bit for bit: on synthetic-stereo frames (two skin tones) with the previous frame's
// hand as the track, and on random colour images with skin-like colours in a hand-shaped contour,
// for several bins, ratios and loose boxes (the AVX2 decision takes at most 256 bins of skin
// colours: never with bin 1, not always with the wider boxes), by both widths; and the node (both
// clean-up routes) against the reference + morphologyEx.
TEST(SkinMask, AdaptEqualsThePlainReference) {
  nodes::SkinMaskParams graph;  // graphs/ng2014_stereo_ar.yaml's
  graph.cb_min = 108, graph.open_px = 11, graph.close_px = 5, graph.adapt = true;
  std::vector<nodes::SkinMaskParams> params{graph};
  for (const cv::Vec4d& v : {cv::Vec4d(1, 0.5, 77, 135), cv::Vec4d(3, 0.3, 60, 150),
                             cv::Vec4d(7, 0.8, 77, 135), cv::Vec4d(4, 0.5, 0, 255)}) {
    nodes::SkinMaskParams q = graph;
    q.adapt_bin = static_cast<int>(v[0]), q.adapt_ratio = v[1];
    q.adapt_cb_min = static_cast<int>(v[2]), q.adapt_cb_max = static_cast<int>(v[3]);
    q.adapt_cr_min = static_cast<int>(v[2]) + 40;
    params.push_back(q);
  }
  struct Case {
    cv::Mat image;
    HandContour hand;
  };
  std::vector<Case> cases;
  for (int seed : {1, 3}) {
    NodeRunner cam("type: synthetic_stereo\nparams: { sequence: palm_pose, seed: " +
                   std::to_string(seed) + " }");
    HandContour prev;
    for (int f = 0; f < 24; ++f) {
      cam.step();
      if (f % 6 > 1) continue;  // pairs of consecutive frames
      const cv::Mat img = cam.output("left").get<cv::Mat>().clone();
      if (f % 6 == 1 && !prev.points.empty()) cases.push_back({img, prev});
      prev = largest_contour(nodes::skin_mask_ycbcr(img, graph));
    }
  }
  cv::RNG rng(3);
  // (30 x 60: a window narrower than the decision's AVX2 step.)
  for (const cv::Size s :
       {cv::Size(640, 480), cv::Size(301, 257), cv::Size(77, 91), cv::Size(30, 60)}) {
    cv::Mat silhouette;
    cv::resize(hand_and_disk(false)(cv::Rect(100, 150, 220, 210)), silhouette, s, 0, 0,
               cv::INTER_NEAREST);
    cv::Mat ycrcb(s, CV_8UC3), img;
    rng.fill(ycrcb, cv::RNG::UNIFORM, 0, 256);
    cv::Mat skin(s, CV_8UC3);
    rng.fill(skin, cv::RNG::UNIFORM, cv::Scalar(60, 125, 80), cv::Scalar(240, 175, 135));
    skin.copyTo(ycrcb, silhouette);
    cv::cvtColor(ycrcb, img, cv::COLOR_YCrCb2BGR);
    cases.push_back({img, largest_contour(silhouette)});
  }
  ASSERT_GE(cases.size(), 10u);
  int added = 0;
  for (const Case& c : cases) {
    const cv::Rect win = track_window(&c.hand, graph.track_margin_px, c.image.size());
    const cv::Mat img = c.image(win);
    std::vector<cv::Point> hand(c.hand.points);
    for (cv::Point& q : hand) q -= win.tl();
    for (const nodes::SkinMaskParams& p : params) {
      const cv::Mat want = adapt_reference(img, hand, p);
      added += cv::countNonZero(want) - cv::countNonZero(nodes::skin_threshold_fused(img, p));
      for (bool wide : {true, false}) {
        cv::Mat chroma;
        cv::Mat got = nodes::skin_threshold_chroma(img, p, chroma, wide);
        nodes::skin_adapt(chroma, hand, p, got, wide);
        ASSERT_EQ(cv::countNonZero(got != want), 0)
            << img.size() << " bin " << p.adapt_bin << " ratio " << p.adapt_ratio << " wide "
            << wide;
      }
    }
    // The node: the window, then the clean-up.
    cv::Mat want = cv::Mat::zeros(c.image.size(), CV_8UC1);
    cv::Mat core = adapt_reference(img, hand, graph);
    cv::morphologyEx(core, core, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {11, 11}));
    cv::morphologyEx(core, core, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    core.copyTo(want(win));
    for (const std::string route : {"fused", "opencv"}) {
      NodeRunner node(
          "type: skin_mask\nparams: { cb_min: 108, open_px: 11, close_px: 5, adapt: true, "
          "route: " +
          route + " }");
      node.set("image", c.image);
      node.set("track", c.hand);
      node.step();
      const cv::Mat& got = node.output("mask").get<cv::Mat>();
      EXPECT_EQ(cv::countNonZero(got != want), 0) << c.image.size() << " " << route;
    }
  }
  EXPECT_GT(added, 10000);  // adapt did add pixels: the comparison is not only eq. (1)'s
}

TEST(HandContour, WrongTypeIsAnError) {
  NodeRunner r("type: hand_contour");
  r.set("mask", cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_THROW(r.step(), RuntimeError);
}

}  // namespace
}  // namespace hf
