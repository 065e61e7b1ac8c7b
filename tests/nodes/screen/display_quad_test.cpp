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

namespace {

using Quad = std::array<cv::Point2f, 4>;

// Draws at 4x and shrinks (INTER_AREA), so edges are anti-aliased and corners sit between
// pixels as a camera would show them.
struct Canvas {
  static constexpr int kScale = 4;
  cv::Mat big;
  Canvas(cv::Size size, cv::Scalar bg)
      : big(size.height * kScale, size.width * kScale, CV_8UC3, bg) {}
  void poly(const Quad& q, cv::Scalar colour) {
    std::vector<cv::Point> p;
    for (const auto& c : q) p.emplace_back(cvRound(c.x * kScale), cvRound(c.y * kScale));
    cv::fillConvexPoly(big, p, colour, cv::LINE_8);
  }
  void rect(cv::Rect2f r, cv::Scalar colour) {
    poly({cv::Point2f(r.x, r.y), cv::Point2f(r.x + r.width, r.y),
          cv::Point2f(r.x + r.width, r.y + r.height), cv::Point2f(r.x, r.y + r.height)},
         colour);
  }
  void disc(cv::Point2f c, float r, cv::Scalar colour) {
    cv::circle(big, cv::Point(cvRound(c.x * kScale), cvRound(c.y * kScale)), cvRound(r * kScale),
               colour, cv::FILLED);
  }
  cv::Mat image(int noise_seed) const {
    cv::Mat small;
    cv::resize(big, small, big.size() / kScale, 0, 0, cv::INTER_AREA);
    cv::Mat n(small.size(), CV_16SC3);
    cv::theRNG().state = static_cast<uint64_t>(noise_seed);
    cv::randn(n, 0, 2.5);
    cv::Mat out;
    small.convertTo(out, CV_16SC3);
    out += n;
    out.convertTo(out, CV_8UC3);
    return out;
  }
};

// The lit area's corners grown by `px` along the diagonals from the centre (the bezel, the lid).
Quad grown(const Quad& q, float px) {
  const cv::Point2f c = (q[0] + q[1] + q[2] + q[3]) * 0.25f;
  Quad out;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f d = q[i] - c;
    out[i] = q[i] + d * (px / static_cast<float>(cv::norm(d)));
  }
  return out;
}

// A desk scene: wall, a second display behind (cut by the top border), the laptop's lid, its
// thin black bezel, and the lit area: dark wallpaper at the left edge, a bright window, a menu
// bar, a glare spot.
cv::Mat laptop_scene(const Quad& lit, bool with_second_display = true) {
  Canvas cv_(cv::Size(800, 600), cv::Scalar(175, 180, 185));
  cv_.rect({0, 430, 800, 170}, cv::Scalar(120, 125, 130));  // desk
  if (with_second_display) {
    cv_.rect({90, -20, 600, 150}, cv::Scalar(25, 25, 25));      // monitor frame
    cv_.rect({100, -20, 580, 140}, cv::Scalar(200, 170, 120));  // its bright picture
    cv_.rect({100, 60, 580, 40}, cv::Scalar(60, 120, 70));      // a hill in it
  }
  cv_.poly(grown(lit, 9), cv::Scalar(70, 70, 72));  // the lid
  cv_.poly(grown(lit, 3), cv::Scalar(12, 12, 12));  // the bezel
  cv_.poly(lit, cv::Scalar(45, 60, 40));            // dark wallpaper
  const cv::Point2f tl = lit[0], br = lit[2];
  const float w = br.x - tl.x, h = br.y - tl.y;
  cv_.rect({tl.x + 0.35f * w, tl.y + 0.25f * h, 0.45f * w, 0.5f * h}, cv::Scalar(235, 235, 235));
  cv_.rect({tl.x + 0.35f * w, tl.y + 0.25f * h, 0.45f * w, 0.05f * h}, cv::Scalar(90, 90, 95));
  cv_.rect({tl.x + 0.05f * w, tl.y + 0.02f * h, 0.9f * w, 0.04f * h}, cv::Scalar(85, 85, 85));
  cv_.disc({tl.x + 0.4f * w, tl.y + 0.15f * h}, 0.06f * w, cv::Scalar(250, 250, 250));
  // The keyboard deck below.
  cv_.rect({br.x - 1.05f * w, br.y + 20, 1.1f * w, 120}, cv::Scalar(60, 60, 62));
  return cv_.image(7);
}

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

const Quad kLit = {cv::Point2f(187.3f, 160.6f), cv::Point2f(612.8f, 156.2f),
                   cv::Point2f(615.4f, 402.7f), cv::Point2f(184.9f, 405.1f)};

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
