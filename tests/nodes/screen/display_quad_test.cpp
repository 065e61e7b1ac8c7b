// line_segments and display_quad (the screen region on real-looking frames): against OpenCV's
// FastLineDetector called directly, and against constructed frames with known lit-area corners:
// a laptop with a thin bezel, dark content reaching the display's edge, bright windows, a glare
// spot, the lid around it, and a second bright display behind it cut by the frame's border.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/fast_line_detector.hpp>
#include <random>

#include "core/error.hpp"
#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/screen/screen_types.hpp"
#include "tests/nodes/screen/constructed_screens.hpp"

namespace {

using screen_test::Canvas;
using screen_test::kLit;
using screen_test::laptop_scene;
using screen_test::Quad;

hf::Packet segments_of(const cv::Mat& img, const std::string& params = "{ scale: 4 }") {
  hf::NodeRunner r("type: line_segments\nparams: " + params);
  r.set("image", img);
  r.step();
  return r.output("lines");
}

hf::Packet quad_of(const cv::Mat& img, const hf::Packet& lines,
                   const hf::ScreenQuad* prior = nullptr, const std::string& params = "{}") {
  hf::NodeRunner r("type: display_quad\nparams: " + params);
  r.set("lines", lines);
  r.set("image", img);
  if (prior) r.set("prior", hf::Packet::make(*prior, {}));
  r.step();
  return r.output("quad");
}

TEST(LineSegments, AreFastLineDetectorsSegmentsOfTheShrunkFrameInInputPixels) {
  const cv::Mat img = laptop_scene(kLit);
  const hf::Packet p = segments_of(img);
  const auto& got = p.get<hf::LineSegments>();
  cv::Mat grey, small;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, small, grey.size() / 4, 0, 0, cv::INTER_AREA);
  std::vector<cv::Vec4f> direct;
  cv::ximgproc::createFastLineDetector(8, 1.414f, 20, 40, 3, false)->detect(small, direct);
  ASSERT_EQ(got.lines.size(), direct.size());
  ASSERT_GT(direct.size(), 4u);
  for (size_t i = 0; i < direct.size(); ++i)
    for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(got.lines[i][k], direct[i][k] * 4 + 1.5f);
  EXPECT_EQ(got.image_size, img.size());
}

TEST(LineSegments, WithARegionOnlySearchesNearIt) {
  const cv::Mat img = laptop_scene(kLit);
  hf::ScreenQuad region;
  region.corners = kLit;
  region.image_size = img.size();
  hf::NodeRunner r("type: line_segments\nparams: { search_margin_frac: 0.1 }");
  r.set("image", img);
  r.set("region", hf::Packet::make(region, {}));
  r.step();
  const auto& got = r.output("lines").get<hf::LineSegments>();
  ASSERT_FALSE(got.lines.empty());
  const cv::Rect box = region.search_box(0.1, img.size());
  for (const auto& l : got.lines) {
    EXPECT_TRUE(box.contains(cv::Point(cvFloor(l[0]), cvFloor(l[1]))));
    EXPECT_TRUE(box.contains(cv::Point(cvFloor(l[2]), cvFloor(l[3]))));
  }
}

TEST(LineSegments, BadInputsAreClearErrors) {
  EXPECT_THROW(segments_of(cv::Mat()), std::exception);
  try {
    segments_of(cv::Mat(60, 80, CV_16UC1, cv::Scalar(1000)));
    FAIL() << "a 16-bit image was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("8UC3 or 8UC1"), std::string::npos) << e.what();
  }
  try {
    segments_of(cv::Mat(60, 80, CV_8UC1, cv::Scalar(0)), "{ canny_low: 90, canny_high: 40 }");
    FAIL() << "canny_low above canny_high was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("canny_low"), std::string::npos) << e.what();
  }
}

TEST(DisplayQuad, FindsTheLitAreaBesideASecondDisplayWithGlareAndDarkEdges) {
  const cv::Mat img = laptop_scene(kLit);
  const hf::Packet q = quad_of(img, segments_of(img));
  ASSERT_FALSE(q.empty()) << "no screen found";
  // The lit area, not the lid (9 px out) or the bezel's outside (3 px out): every corner within
  // 2 px (the lit-edge step is judged half-way between the bezel and the picture beside it).
  const auto& got = q.get<hf::ScreenQuad>();
  for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(got.corners[k] - kLit[k]), 2.0) << k;
}

TEST(DisplayQuad, EveryFitFindsTheLitArea) {
  // Each way of moving a candidate onto the lit edge (a line near each corner; one bowed curve
  // per side through most of its stretches) finds the same corners on the same frame.
  const cv::Mat img = laptop_scene(kLit);
  const hf::Packet lines = segments_of(img);
  for (const char* fit : {"corners", "sides", "sides_then_corners"}) {
    const hf::Packet q = quad_of(img, lines, nullptr, std::string("{ fit: ") + fit + " }");
    ASSERT_FALSE(q.empty()) << fit;
    const auto& got = q.get<hf::ScreenQuad>();
    for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(got.corners[k] - kLit[k]), 2.0) << fit << k;
  }
}

TEST(DisplayQuad, AVideosDarkBarDoesNotCutThePicture) {
  // A TV (16:9) whose video has a dark control bar with a bright progress line along its bottom:
  // the bar is nearly as dark as the bezel, so the line above it looks like the picture's
  // bottom edge. The quad then stops 12 % of the picture short; a display's proportions
  // (max_aspect 2) leave no quad or the whole picture, never the cut one.
  const Quad tv = {cv::Point2f(200.4f, 150.3f), cv::Point2f(600.2f, 148.6f),
                   cv::Point2f(601.5f, 374.1f), cv::Point2f(199.1f, 375.8f)};
  Canvas c(cv::Size(800, 600), cv::Scalar(150, 160, 170));
  c.rect({0, 470, 800, 130}, cv::Scalar(90, 120, 150));
  c.poly(screen_test::grown(tv, 6), cv::Scalar(14, 14, 14));
  c.poly(tv, cv::Scalar(170, 150, 120));                  // sky
  c.rect({200, 260, 402, 120}, cv::Scalar(60, 130, 70));  // hills
  c.rect({198, 348, 406, 30}, cv::Scalar(22, 22, 22));    // the control bar
  c.rect({215, 361, 300, 2}, cv::Scalar(200, 200, 200));  // its progress line
  c.disc({300, 200}, 25, cv::Scalar(250, 250, 250));      // glare
  const cv::Mat img = c.image(13);
  const hf::Packet lines = segments_of(img);
  const hf::Packet loose = quad_of(img, lines, nullptr, "{ max_aspect: 2.6 }");
  ASSERT_FALSE(loose.empty()) << "the constructed frame no longer tests the cut";
  EXPECT_GT(cv::norm(loose.get<hf::ScreenQuad>().corners[2] - tv[2]), 15.0)
      << "without the proportions the cut quad is found";
  const hf::Packet q = quad_of(img, lines, nullptr, "{ max_aspect: 2 }");
  if (!q.empty())
    for (int k = 0; k < 4; ++k)
      EXPECT_LT(cv::norm(q.get<hf::ScreenQuad>().corners[k] - tv[k]), 3.0) << k;
}

TEST(DisplayQuad, NoLitDisplayGivesNothing) {
  // The same room without the laptop: the second display is cut by the border, a book and a
  // window frame are quadrilaterals without a lit picture in a dark bezel.
  Canvas c(cv::Size(800, 600), cv::Scalar(175, 180, 185));
  c.rect({0, 430, 800, 170}, cv::Scalar(120, 125, 130));
  c.rect({90, -20, 600, 150}, cv::Scalar(25, 25, 25));
  c.rect({100, -20, 580, 140}, cv::Scalar(200, 170, 120));
  c.rect({250, 250, 300, 160}, cv::Scalar(40, 90, 160));    // a book
  c.rect({600, 200, 150, 200}, cv::Scalar(230, 230, 225));  // a window, white frame
  c.rect({610, 210, 130, 180}, cv::Scalar(200, 190, 150));
  const cv::Mat img = c.image(3);
  EXPECT_TRUE(quad_of(img, segments_of(img)).empty());
}

TEST(DisplayQuad, ASwitchedOffDisplayIsNoScreen) {
  // The laptop of laptop_scene switched off: its display area a little lighter than the bezel,
  // a reflection band across it, a hand in front of it (the spread a picture would have).
  Canvas c(cv::Size(800, 600), cv::Scalar(175, 180, 185));
  c.rect({0, 430, 800, 170}, cv::Scalar(120, 125, 130));
  c.poly(screen_test::grown(kLit, 9), cv::Scalar(70, 70, 72));
  c.poly(screen_test::grown(kLit, 3), cv::Scalar(12, 12, 12));
  c.poly(kLit, cv::Scalar(30, 30, 32));
  c.rect({230, 200, 300, 40}, cv::Scalar(40, 40, 42));
  c.disc({400, 300}, 45, cv::Scalar(120, 150, 200));
  c.rect({360, 300, 80, 300}, cv::Scalar(120, 150, 200));
  const cv::Mat img = c.image(11);
  const hf::Packet lines = segments_of(img);
  // The same frame passes every other check (its sides are the display's, with a dark bezel):
  // only the picture's brightness over the bezel tells that nothing is lit.
  const hf::Packet unlit = quad_of(img, lines, nullptr, "{ min_lit_contrast: 0 }");
  ASSERT_FALSE(unlit.empty()) << "the constructed frame no longer tests the lit check";
  EXPECT_TRUE(quad_of(img, lines).empty());
  // Lit, the same display is found.
  const cv::Mat lit = laptop_scene(kLit);
  EXPECT_FALSE(quad_of(lit, segments_of(lit)).empty());
}

TEST(DisplayQuad, TrackedThroughAHandOverACorner) {
  const cv::Mat clear = laptop_scene(kLit);
  Canvas c(cv::Size(800, 600), cv::Scalar(0, 0, 0));
  c.big = cv::Mat();
  cv::resize(clear, c.big, clear.size() * Canvas::kScale, 0, 0, cv::INTER_NEAREST);
  // A skin-coloured hand over the bottom-right corner.
  c.disc({600, 395}, 45, cv::Scalar(120, 150, 200));
  c.rect({560, 395, 90, 205}, cv::Scalar(120, 150, 200));
  const cv::Mat img = c.image(5);
  const hf::Packet lines = segments_of(img);
  hf::ScreenQuad prior;
  prior.corners = kLit;
  for (auto& p : prior.corners) p += cv::Point2f(2.0f, -1.5f);  // last frame's, a little off
  prior.image_size = img.size();
  const hf::Packet q = quad_of(img, lines, &prior);
  ASSERT_FALSE(q.empty()) << "lost under the hand";
  const auto& got = q.get<hf::ScreenQuad>();
  for (int k = 0; k < 3; ++k) EXPECT_LT(cv::norm(got.corners[k] - kLit[k]), 1.5) << k;
  EXPECT_LT(cv::norm(got.corners[2] - kLit[2]), 4.0);  // hidden: kept from the prior's lines
}

TEST(DisplayQuad, BadInputsAreClearErrors) {
  const cv::Mat img = laptop_scene(kLit);
  const hf::Packet lines = segments_of(img);
  try {
    quad_of(cv::Mat(), lines);
    FAIL() << "an empty image was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("image"), std::string::npos) << e.what();
  }
  try {
    quad_of(img, lines, nullptr, "{ fit: lines }");
    FAIL() << "an unknown fit was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("fit"), std::string::npos) << e.what();
  }
  try {
    quad_of(cv::Mat(600, 800, CV_16UC1, cv::Scalar(0)), lines);
    FAIL() << "a 16-bit image was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("8UC3 or 8UC1"), std::string::npos) << e.what();
  }
  try {
    quad_of(cv::Mat(300, 400, CV_8UC1, cv::Scalar(0)), lines);
    FAIL() << "segments of another image size were accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("800x600"), std::string::npos) << e.what();
  }
  try {
    quad_of(img, lines, nullptr, "{ min_aspect: 3, max_aspect: 2 }");
    FAIL() << "min_aspect above max_aspect was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("min_aspect"), std::string::npos) << e.what();
  }
}

}  // namespace
