// The screen-region chain of the egocentric system, node by node, against OpenCV called directly
// and against constructed images with known geometry.
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/screen/harris_refine.hpp"
#include "nodes/screen/screen_types.hpp"

namespace {

using Quad = std::array<cv::Point2f, 4>;

// A lit display (bright) inside a dark bezel on a mid-grey desk, corners TL, TR, BR, BL.
cv::Mat drawn_screen(const Quad& q) {
  cv::Mat img(600, 800, CV_8UC3, cv::Scalar(110, 120, 130));
  std::vector<cv::Point> bezel, lit;
  const cv::Point2f c = (q[0] + q[1] + q[2] + q[3]) * 0.25f;
  for (const auto& p : q) {
    bezel.emplace_back(cvRound(c.x + (p.x - c.x) * 1.08f), cvRound(c.y + (p.y - c.y) * 1.1f));
    lit.emplace_back(cvRound(p.x), cvRound(p.y));
  }
  cv::fillConvexPoly(img, bezel, cv::Scalar(20, 20, 20));
  cv::fillConvexPoly(img, lit, cv::Scalar(235, 200, 180));
  return img;
}

// Runs one node on one input set and returns the output packet of `port`.
template <class... Inputs>
hf::Packet run_one(const std::string& yaml, const std::string& port, Inputs&&... inputs) {
  hf::NodeRunner r(yaml);
  (r.set(inputs.first, inputs.second), ...);
  r.step();
  return r.output(port);
}

struct Chain {
  hf::Packet edges, lines, oriented, extended, crossings, corners, refined;
};

Chain run_chain(const cv::Mat& img, const std::string& select = "contrast") {
  Chain c;
  c.edges = run_one("type: canny_edges", "edges", std::pair{"image", hf::Packet::make(img, {})});
  c.lines = run_one("type: hough_lines", "lines", std::pair{"edges", c.edges});
  c.oriented = run_one("type: line_filter", "lines", std::pair{"lines", c.lines});
  c.extended = run_one("type: line_extend", "lines", std::pair{"lines", c.oriented});
  c.crossings = run_one("type: line_intersections", "points", std::pair{"lines", c.extended});
  hf::NodeRunner r("type: screen_corners\nparams: { select: " + select + " }");
  r.set("points", c.crossings);
  r.set("image", img);
  r.set("edges", c.edges);
  r.step();
  c.corners = r.output("quad");
  if (!c.corners.empty())
    c.refined =
        run_one("type: harris_refine", "quad", std::pair{"image", hf::Packet::make(img, {})},
                std::pair{"quad", c.corners});
  return c;
}

double max_corner_error(const hf::ScreenQuad& got, const Quad& want) {
  double e = 0;
  for (int i = 0; i < 4; ++i) e = std::max(e, cv::norm(got.corners[i] - want[i]));
  return e;
}

TEST(CannyEdges, EqualsBlurThenCanny) {
  cv::Mat img = drawn_screen({{{200, 150}, {600, 160}, {590, 420}, {210, 410}}});
  const hf::Packet got_packet =
      run_one("type: canny_edges\nparams: { blur_ksize: 5, low: 50, high: 150 }", "edges",
              std::pair{"image", hf::Packet::make(img, {})});
  const auto& got = got_packet.get<cv::Mat>();
  cv::Mat grey, want;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(grey, grey, {5, 5}, 0);
  cv::Canny(grey, want, 50, 150);
  EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(got), 1000);
}

// With the last region, only hough_lines' search box is computed: there the edges are the whole
// image's (bit for bit on this drawn screen), outside it 0; an 8UC1 input is left as it was.
TEST(CannyEdges, WithARegionComputesOnlyTheSearchBox) {
  cv::Mat img = drawn_screen({{{200, 150}, {600, 160}, {590, 420}, {210, 410}}});
  cv::rectangle(img, {20, 20}, {120, 560}, cv::Scalar(250, 250, 250), cv::FILLED);  // far left
  hf::ScreenQuad last;
  last.image_size = {800, 600};
  last.corners = {{{205, 152}, {598, 162}, {588, 418}, {212, 408}}};
  const cv::Rect box = last.search_box(0.1, img.size());
  const std::string yaml =
      "type: canny_edges\nparams: { blur_ksize: 5, low: 50, high: 150, search_margin_frac: 0.1 }";
  for (const bool grey : {false, true}) {
    cv::Mat in = img;
    if (grey) cv::cvtColor(img, in, cv::COLOR_BGR2GRAY);
    const cv::Mat before = in.clone();
    const cv::Mat whole =
        run_one(yaml, "edges", std::pair{"image", hf::Packet::make(in, {})}).get<cv::Mat>().clone();
    hf::NodeRunner r(yaml);
    r.set("image", in);
    r.set("region", last);
    r.step();
    const cv::Mat got = r.output("edges").get<cv::Mat>().clone();
    ASSERT_EQ(got.size(), img.size());
    EXPECT_EQ(cv::norm(got(box), whole(box), cv::NORM_INF), 0) << grey;
    EXPECT_GT(cv::countNonZero(got(box)), 1000) << grey;
    EXPECT_EQ(cv::countNonZero(got) - cv::countNonZero(got(box)), 0) << grey;
    EXPECT_GT(cv::countNonZero(whole(cv::Rect(10, 10, 120, 560))), 500) << grey;  // outside
    EXPECT_EQ(cv::norm(in, before, cv::NORM_INF), 0) << "the input is not blurred in place";
  }
}

TEST(HoughLines, EqualsHoughLinesP) {
  cv::Mat edges = cv::Mat::zeros(600, 800, CV_8UC1);
  cv::rectangle(edges, {150, 100}, {650, 450}, cv::Scalar(255), 1);
  const hf::Packet got_packet =
      run_one("type: hough_lines", "lines", std::pair{"edges", hf::Packet::make(edges, {})});
  const auto& got = got_packet.get<hf::LineSegments>();
  std::vector<cv::Vec4i> want;
  cv::HoughLinesP(edges, want, 1, CV_PI / 180, 80, 0.15 * 800, 25);
  ASSERT_EQ(got.lines.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(got.lines[i][k], want[i][k]);
  EXPECT_GE(got.lines.size(), 4u);
}

TEST(HoughLines, SearchesOnlyNearTheLastRegion) {
  cv::Mat edges = cv::Mat::zeros(600, 800, CV_8UC1);
  cv::rectangle(edges, {150, 100}, {650, 450}, cv::Scalar(255), 1);
  cv::line(edges, {0, 560}, {799, 560}, cv::Scalar(255), 1);  // far below the screen
  hf::ScreenQuad last;
  last.image_size = {800, 600};
  last.corners = {{{152, 102}, {648, 102}, {648, 448}, {152, 448}}};
  hf::NodeRunner r("type: hough_lines\nparams: { search_margin_frac: 0.1 }");
  r.set("edges", edges);
  r.set("region", last);
  r.step();
  const auto& got = r.output("lines").get<hf::LineSegments>();
  ASSERT_GE(got.lines.size(), 4u);
  bool top = false;
  for (const auto& l : got.lines) {
    EXPECT_LT(l[1], 500) << "the line at y = 560 lies outside the search box";
    top |= l[1] == 100 && l[3] == 100 && std::abs(l[2] - l[0]) > 400;
  }
  EXPECT_TRUE(top) << "the screen's top edge, in full-image coordinates";
}

// band_frac: inside the search box, only edges near the last region's sides vote: a long line
// across the screen's content is gone, the screen's sides are still found.
TEST(HoughLines, WithABandOnlyEdgesNearTheRegionsSidesVote) {
  cv::Mat edges = cv::Mat::zeros(600, 800, CV_8UC1);
  cv::rectangle(edges, {150, 100}, {650, 450}, cv::Scalar(255), 1);
  cv::line(edges, {160, 280}, {640, 280}, cv::Scalar(255), 1);  // inside the screen
  hf::ScreenQuad last;
  last.image_size = {800, 600};
  last.corners = {{{156, 104}, {646, 98}, {652, 446}, {148, 452}}};
  const auto lines = [&](const std::string& params) {
    hf::NodeRunner r("type: hough_lines\nparams: { " + params + " }");
    r.set("edges", edges);
    r.set("region", last);
    r.step();
    return r.output("lines").get<hf::LineSegments>().lines;
  };
  const auto inner = [](const std::vector<cv::Vec4f>& ls) {
    return std::count_if(ls.begin(), ls.end(), [](const cv::Vec4f& l) {
      return std::abs(l[1] - 280) < 2 && std::abs(l[3] - 280) < 2;
    });
  };
  const auto sides = [](const std::vector<cv::Vec4f>& ls) {
    int top = 0, bottom = 0, left = 0, right = 0;
    for (const auto& l : ls) {
      top += l[1] == 100 && l[3] == 100;
      bottom += l[1] == 450 && l[3] == 450;
      left += l[0] == 150 && l[2] == 150;
      right += l[0] == 650 && l[2] == 650;
    }
    return top > 0 && bottom > 0 && left > 0 && right > 0;
  };
  const auto all = lines("band_frac: 0"), band = lines("band_frac: 0.1");
  EXPECT_GT(inner(all), 0);
  EXPECT_EQ(inner(band), 0);
  EXPECT_TRUE(sides(all));
  EXPECT_TRUE(sides(band));
}

TEST(LineFilter, KeepsLongNearAxisSegmentsOnly) {
  hf::LineSegments in;
  in.image_size = {800, 600};
  in.lines = {{0, 100, 400, 130},     // 4.3 degrees, 401 px: horizontal
              {300, 0, 320, 500},     // 2.3 degrees off vertical: vertical
              {0, 0, 300, 200},       // 33.7 degrees: dropped
              {10, 10, 60, 12},       // horizontal but 50 px < 80: dropped
              {700, 100, 690, 150}};  // vertical but 51 px < 60: dropped
  const hf::Packet got_packet =
      run_one("type: line_filter", "lines", std::pair{"lines", hf::Packet::make(in, {})});
  const auto& got = got_packet.get<hf::OrientedLines>();
  ASSERT_EQ(got.horizontal.size(), 1u);
  ASSERT_EQ(got.vertical.size(), 1u);
  EXPECT_EQ(got.horizontal[0], in.lines[0]);
  EXPECT_EQ(got.vertical[0], in.lines[1]);
}

TEST(LineExtend, ReachesTheBordersOnTheSameLineAndMergesDuplicates) {
  hf::OrientedLines in;
  in.image_size = {800, 600};
  in.horizontal = {{100, 200, 300, 210}, {120, 201, 260, 208}};  // the same edge twice
  in.vertical = {{400, 100, 410, 300}};
  const hf::Packet got_packet =
      run_one("type: line_extend", "lines", std::pair{"lines", hf::Packet::make(in, {})});
  const auto& got = got_packet.get<hf::OrientedLines>();
  ASSERT_EQ(got.horizontal.size(), 1u);
  ASSERT_EQ(got.vertical.size(), 1u);
  EXPECT_TRUE(got.extended);
  const cv::Vec4f h = got.horizontal[0], v = got.vertical[0];
  EXPECT_FLOAT_EQ(h[0], 0);
  EXPECT_FLOAT_EQ(h[2], 799);
  EXPECT_NEAR(h[1], 195, 1e-3);  // y = 200 + (x - 100) / 20
  EXPECT_NEAR(h[3], 200 + 699 / 20.0, 1e-3);
  EXPECT_FLOAT_EQ(v[1], 0);
  EXPECT_FLOAT_EQ(v[3], 599);
  EXPECT_NEAR(v[0], 395, 1e-3);  // x = 400 + (y - 100) / 20
}

TEST(LineIntersections, KnownCrossings) {
  hf::OrientedLines in;
  in.image_size = {800, 600};
  in.horizontal = {{0, 100, 799, 100}, {0, 400, 799, 480}};
  in.vertical = {{200, 0, 200, 599}, {600, 0, 700, 599}, {900, 0, 900, 599}};
  const hf::Packet got_packet =
      run_one("type: line_intersections", "points", std::pair{"lines", hf::Packet::make(in, {})});
  const auto& got = got_packet.get<hf::LineIntersections>();
  ASSERT_EQ(got.horizontal, 2);
  ASSERT_EQ(got.vertical, 3);
  EXPECT_NEAR(cv::norm(got.at(0, 0) - cv::Point2f(200, 100)), 0, 1e-3);
  // x = 600 + y / 5.99 on the second vertical, y = 100 on the first horizontal.
  EXPECT_NEAR(got.at(0, 1).x, 600 + 100 * 100 / 599.0, 1e-3);
  // y = 400 + 80 x / 799 on the second horizontal crossed with x = 200.
  EXPECT_NEAR(got.at(1, 0).y, 400 + 80 * 200 / 799.0, 1e-3);
  EXPECT_TRUE(got.valid(1, 1));
  EXPECT_FALSE(got.valid(0, 2));  // x = 900 lies outside the 800 px wide image
}

TEST(ScreenChain, FindsTheCornersOfADrawnScreen) {
  const Quad truth{{{231, 176}, {593, 172}, {580, 391}, {246, 386}}};
  const Chain c = run_chain(drawn_screen(truth));
  ASSERT_FALSE(c.corners.empty());
  EXPECT_LT(max_corner_error(c.corners.get<hf::ScreenQuad>(), truth), 2.0);
  ASSERT_FALSE(c.refined.empty());
  EXPECT_LT(max_corner_error(c.refined.get<hf::ScreenQuad>(), truth), 2.0);
}

TEST(ScreenChain, ExtremeAndSupportSelectionOnAPlainScreen) {
  const Quad truth{{{200, 150}, {600, 150}, {600, 450}, {200, 450}}};
  cv::Mat img(600, 800, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(img, {200, 150}, {600, 450}, cv::Scalar(230, 230, 230), cv::FILLED);
  for (const char* select : {"extreme", "support"}) {
    const Chain c = run_chain(img, select);
    ASSERT_FALSE(c.corners.empty()) << select;
    EXPECT_LT(max_corner_error(c.corners.get<hf::ScreenQuad>(), truth), 2.0) << select;
  }
}

TEST(ScreenChain, NoScreenIsAnEmptyRegionNotAWrongOne) {
  cv::Mat img(600, 800, CV_8UC3, cv::Scalar(120, 120, 120));
  cv::line(img, {0, 300}, {799, 300}, cv::Scalar(250, 250, 250), 3);  // one edge, no quadrilateral
  for (const char* select : {"extreme", "contrast", "support"})
    EXPECT_TRUE(run_chain(img, select).corners.empty()) << select;
}

TEST(HarrisRefine, PullsAnOffsetCornerBackToTheTrueOne) {
  cv::Mat grey(200, 200, CV_8UC1, cv::Scalar(20));
  cv::rectangle(grey, {80, 70}, {199, 199}, cv::Scalar(230), cv::FILLED);
  hf::nodes::HarrisRefineParams p;
  const cv::Point2f got = hf::nodes::harris_refine_point(grey, {83, 67}, p);
  EXPECT_LT(cv::norm(got - cv::Point2f(80, 70)), 1.5);
  // Nothing but a flat patch within the window: the corner stays.
  EXPECT_EQ(hf::nodes::harris_refine_point(grey, {20, 20}, p), cv::Point2f(20, 20));
}

TEST(ScreenPose, RecoversAKnownPose) {
  const cv::Matx33d K(560, 0, 399.5, 0, 560, 299.5, 0, 0, 1);
  const cv::Vec3d rvec(0.3, -0.1, 0.05), tvec(-150, -80, 600);
  const std::vector<cv::Point3f> model{{0, 0, 0}, {344, 0, 0}, {344, 194, 0}, {0, 194, 0}};
  std::vector<cv::Point2f> img;
  cv::projectPoints(model, rvec, tvec, K, cv::noArray(), img);
  hf::ScreenQuad q;
  q.image_size = {800, 600};
  for (int i = 0; i < 4; ++i) q.corners[i] = img[i];
  const hf::Packet pose_packet =
      run_one("type: screen_pose\nparams: { width_mm: 344, height_mm: 194 }", "pose",
              std::pair{"quad", hf::Packet::make(q, {})});
  const auto& pose = pose_packet.get<hf::ScreenPose>();
  EXPECT_LT(cv::norm(pose.tvec - tvec), 1.0);
  EXPECT_LT(cv::norm(pose.rvec - rvec), 1e-3);
  EXPECT_LT(pose.reprojection_px, 0.01);
}

TEST(ScreenRegion, SmoothsHoldsAndForgets) {
  hf::NodeRunner r(
      "type: screen_region\nparams: { alpha: 0.25, hold_frames: 2, confirm_frames: 2 }");
  hf::ScreenQuad a;
  a.image_size = {800, 600};
  a.corners = {{{100, 100}, {500, 100}, {500, 400}, {100, 400}}};
  r.set("quad", a);
  r.step();
  EXPECT_EQ(r.get<hf::ScreenQuad>("region")->corners[0], cv::Point2f(100, 100));
  hf::ScreenQuad b = a;
  for (auto& c : b.corners) c += cv::Point2f(8, 0);  // small motion: smoothed
  r.set("quad", b);
  r.step();
  EXPECT_NEAR(r.get<hf::ScreenQuad>("region")->corners[0].x, 102, 1e-4);
  hf::ScreenQuad far = a;
  for (auto& c : far.corners) c += cv::Point2f(200, 0);  // a jump: adopted on its 2nd frame
  r.set("quad", far);
  r.step();
  EXPECT_NEAR(r.get<hf::ScreenQuad>("region")->corners[0].x, 102, 1e-4);
  r.set("quad", far);
  r.step();
  EXPECT_EQ(r.get<hf::ScreenQuad>("region")->corners[0], cv::Point2f(300, 100));
  r.step();  // missing 1, 2: held
  r.step();
  ASSERT_NE(r.get<hf::ScreenQuad>("region"), nullptr);
  r.step();  // missing 3 > hold_frames: gone
  EXPECT_EQ(r.get<hf::ScreenQuad>("region"), nullptr);
}

}  // namespace
