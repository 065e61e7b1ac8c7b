#include "nodes/screen/screen_corners.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec ScreenCorners::spec() {
  return SpecBuilder<ScreenCorners>("screen_corners", "screen")
      .summary(
          "Picks the screen's TL/TR/BR/BL corners among the line intersections (extreme "
          "points, or the quadrilateral with the strongest bright-inside edges).")
      .reference("002_... (ESP32 first-person system), Sec. II-D, Corner Extraction")
      .input<LineIntersections>("points", "the intersection grid")
      .optional_input<cv::Mat>("image", "8UC3 or 8UC1 frame (select: contrast)", {"8UC3", "8UC1"})
      .optional_input<cv::Mat>("edges", "8UC1 edge map (select: support)", {"8UC1"})
      .output<ScreenQuad>("quad", "the four corners; empty = no plausible screen")
      .choice(&Params::select, "select", "extreme (the paper), contrast or support",
              {"extreme", "contrast", "support"})
      .param(&Params::min_side_frac, "min_side_frac",
             "shortest side, as a fraction of the smaller image side", 0, 1)
      .param(&Params::min_contrast, "min_contrast",
             "contrast: smallest grey step across the weakest edge", 0, 255)
      .param(&Params::min_support, "min_support",
             "support: smallest fraction of each side lying on edge pixels", 0, 1)
      .param(&Params::edge_offset_px, "edge_offset_px",
             "contrast: distance of the inside/outside samples from an edge (px)", 1, 50)
      .param(&Params::max_lines, "max_lines",
             "contrast/support: use at most this many lines per orientation (the first ones)", 2,
             1000)
      .parallel()
      .example(
          "- id: corners\n  type: screen_corners\n"
          "  inputs: { points: crossings.points, image: camera.frame }\n"
          "  params: { select: contrast, min_contrast: 25 }")
      .build();
}

namespace {

using Quad = std::array<cv::Point2f, 4>;

Quad extreme_corners(const LineIntersections& in, bool& any) {
  Quad q{};
  double best[4] = {1e18, -1e18, -1e18, -1e18};
  any = false;
  for (size_t i = 0; i < in.points.size(); ++i) {
    if (!in.inside[i]) continue;
    const cv::Point2f p = in.points[i];
    any = true;
    if (p.x + p.y < best[0]) best[0] = p.x + p.y, q[0] = p;
    if (p.x - p.y > best[1]) best[1] = p.x - p.y, q[1] = p;
    if (p.x + p.y > best[2]) best[2] = p.x + p.y, q[2] = p;
    if (p.y - p.x > best[3]) best[3] = p.y - p.x, q[3] = p;
  }
  return q;
}

// The mean grey step (inside minus outside) across edge a->b of a clockwise quadrilateral.
double edge_step(const cv::Mat& grey, cv::Point2f a, cv::Point2f b, int off) {
  constexpr int kSamples = 24;
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  // Clockwise with y down: the inward normal of a->b is (-dy, dx) / len.
  const double nx = -(b.y - a.y) / len, ny = (b.x - a.x) / len;
  double sum = 0;
  int n = 0;
  for (int i = 1; i < kSamples; ++i) {
    const double t = static_cast<double>(i) / kSamples;
    const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
    const int xi = cvRound(x + off * nx), yi = cvRound(y + off * ny);
    const int xo = cvRound(x - off * nx), yo = cvRound(y - off * ny);
    if (xi < 0 || yi < 0 || xo < 0 || yo < 0 || xi >= grey.cols || xo >= grey.cols ||
        yi >= grey.rows || yo >= grey.rows)
      continue;
    sum += grey.at<uchar>(yi, xi) - grey.at<uchar>(yo, xo);
    ++n;
  }
  return n > kSamples / 2 ? sum / n : -255.0;
}

// The fraction of samples along a->b within one pixel of an edge pixel (`edges` pre-dilated).
double edge_support(const cv::Mat& edges, cv::Point2f a, cv::Point2f b) {
  constexpr int kSamples = 32;
  int on = 0, n = 0;
  for (int i = 0; i <= kSamples; ++i) {
    const double t = static_cast<double>(i) / kSamples;
    const int x = cvRound(a.x + t * (b.x - a.x)), y = cvRound(a.y + t * (b.y - a.y));
    if (x < 0 || y < 0 || x >= edges.cols || y >= edges.rows) continue;
    ++n;
    on += edges.at<uchar>(y, x) != 0;
  }
  return n ? static_cast<double>(on) / (kSamples + 1) : 0.0;
}

// Line indices sorted by their mean coordinate across the image (y for horizontal, x for
// vertical), so pairs (i < j) are (top, bottom) or (left, right).
std::vector<int> order_by_position(const LineIntersections& in, bool horizontal, int max_lines) {
  const int n = std::min(horizontal ? in.horizontal : in.vertical, max_lines);
  std::vector<double> key(static_cast<size_t>(n), 0.0);
  const int other = horizontal ? in.vertical : in.horizontal;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < other; ++k) {
      const cv::Point2f& p = horizontal ? in.at(i, k) : in.at(k, i);
      key[static_cast<size_t>(i)] += horizontal ? p.y : p.x;
    }
  }
  std::vector<int> idx(static_cast<size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return key[a] < key[b]; });
  return idx;
}

}  // namespace

void ScreenCorners::process(ProcessContext& ctx) {
  const auto& in = ctx.require<LineIntersections>("points");
  const double min_side = p_.min_side_frac * std::min(in.image_size.width, in.image_size.height);
  ScreenQuad out;
  out.image_size = in.image_size;
  if (p_.select == "extreme") {
    bool any = false;
    out.corners = extreme_corners(in, any);
    if (any && plausible_quad(out.corners, min_side)) ctx.emit("quad", std::move(out));
    return;
  }
  const auto hs = order_by_position(in, true, p_.max_lines);
  const auto vs = order_by_position(in, false, p_.max_lines);
  // Every quadrilateral of two horizontal and two vertical lines, in TL, TR, BR, BL order.
  auto for_each_quad = [&](auto&& fn) {
    for (size_t a = 0; a < hs.size(); ++a)
      for (size_t b = a + 1; b < hs.size(); ++b)
        for (size_t c = 0; c < vs.size(); ++c)
          for (size_t d = c + 1; d < vs.size(); ++d) {
            const int t = hs[a], bo = hs[b], l = vs[c], r = vs[d];
            if (!in.valid(t, l) || !in.valid(t, r) || !in.valid(bo, r) || !in.valid(bo, l))
              continue;
            const Quad q{in.at(t, l), in.at(t, r), in.at(bo, r), in.at(bo, l)};
            if (plausible_quad(q, min_side)) fn(q);
          }
  };
  if (p_.select == "support") {
    const cv::Mat* e = ctx.get<cv::Mat>("edges");
    if (!e) throw RuntimeError("screen_corners: select 'support' needs the 'edges' input");
    check_mat(*e, CV_8UC1, "input 'edges'");
    cv::Mat near;
    cv::dilate(*e, near, cv::Mat());
    double best_area = 0;
    for_each_quad([&](const Quad& q) {
      const double area = quad_area(q);
      if (area <= best_area) return;
      double weakest = 1;
      for (int k = 0; k < 4 && weakest >= p_.min_support; ++k)
        weakest = std::min(weakest, edge_support(near, q[k], q[(k + 1) % 4]));
      if (weakest >= p_.min_support) best_area = area, out.corners = q, out.score = weakest;
    });
    if (best_area > 0) ctx.emit("quad", std::move(out));
    return;
  }
  const cv::Mat* img = ctx.get<cv::Mat>("image");
  if (!img) throw RuntimeError("screen_corners: select 'contrast' needs the 'image' input");
  cv::Mat grey;
  if (img->type() == CV_8UC3)
    cv::cvtColor(*img, grey, cv::COLOR_BGR2GRAY);
  else
    check_mat(*img, CV_8UC1, "input 'image'"), grey = *img;
  double best = p_.min_contrast;
  bool found = false;
  for_each_quad([&](const Quad& q) {
    double weakest = 1e9;
    for (int e = 0; e < 4 && weakest > best; ++e)
      weakest = std::min(weakest, edge_step(grey, q[e], q[(e + 1) % 4], p_.edge_offset_px));
    if (weakest > best) best = weakest, out.corners = q, found = true;
  });
  if (!found) return;
  out.score = best;
  ctx.emit("quad", std::move(out));
}

HF_REGISTER_NODE(ScreenCorners)

}  // namespace hf::nodes
