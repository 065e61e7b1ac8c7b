#include "nodes/screen/display_quad.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/screen/display_edges.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec DisplayQuad::spec() {
  return SpecBuilder<DisplayQuad>("display_quad", "screen")
      .summary(
          "The lit display's corners from line segments: candidate quadrilaterals moved onto "
          "the picture's edge and checked along every side and at every corner; none when "
          "nothing convinces.")
      .reference("002_... (ESP32 first-person system), Sec. II-C..E: the screen region")
      .input<LineSegments>("lines", "segments of the frame (line_segments)")
      .input<cv::Mat>("image", "8UC3 BGR or 8UC1 frame the segments came from", {"8UC3", "8UC1"})
      .optional_input<ScreenQuad>("prior", "last frame's quad (feedback @prev): tried first")
      .output<ScreenQuad>("quad", "TL, TR, BR, BL of the lit area; empty = no screen")
      .param(&Params::merge_px, "merge_px",
             "segments this close (px) to one line and within 5 degrees of it are one line", 0.5,
             100)
      .param(&Params::max_tilt_deg, "max_tilt_deg",
             "largest angle of a side from horizontal or vertical (degrees)", 1, 44)
      .param(&Params::min_coverage, "min_coverage",
             "smallest fraction of each candidate side covered by segments", 0, 1)
      .param(&Params::min_width_frac, "min_width_frac",
             "narrowest display, as a fraction of the frame width", 0, 1)
      .param(&Params::min_aspect, "min_aspect", "smallest width/height of a display", 0.1, 10)
      .param(&Params::max_aspect, "max_aspect", "largest width/height of a display", 0.1, 10)
      .param(&Params::max_opposite_deg, "max_opposite_deg",
             "largest angle between opposite sides (degrees): a display seen from the front "
             "stays nearly a parallelogram",
             0, 90)
      .param(&Params::candidates, "candidates", "candidates checked per frame, largest first", 1,
             10000)
      .choice(&Params::fit, "fit",
              "how a candidate is moved onto the lit edge: corners (a line near each corner), "
              "sides (one bowed curve per side through most of 8 stretches), or "
              "sides_then_corners (corners when sides fails)",
              {"corners", "sides", "sides_then_corners"})
      .param(&Params::fit_tol_px, "fit_tol_px",
             "fit sides: a stretch's edge within this many px of the side's curve is on it", 0.1,
             20)
      .param(&Params::step, "step", "grey levels of an edge step (display_edges.hpp)", 1, 255)
      .param(&Params::dark_frac, "dark_frac",
             "a bezel is darker than this fraction of the way from the frame's 5th percentile "
             "to its median",
             0, 1)
      .param(&Params::min_side_support, "min_side_support",
             "smallest supported fraction along every side", 0, 1)
      .param(&Params::min_mean_support, "min_mean_support",
             "smallest supported fraction along the four sides on average", 0, 1)
      .param(&Params::min_corner_support, "min_corner_support",
             "smallest supported fraction of both sides next to every corner (tracking: two "
             "corners)",
             0, 1)
      .param(&Params::track_side_support, "track_side_support",
             "min_side_support for the last frame's screen", 0, 1)
      .param(&Params::track_mean_support, "track_mean_support",
             "min_mean_support for the last frame's screen (then two corners suffice)", 0, 1)
      .param(&Params::min_interior_std, "min_interior_std",
             "smallest grey-level spread of the picture area", 0, 255)
      .param(&Params::min_lit_contrast, "min_lit_contrast",
             "smallest grey-level excess of the picture area's 75th percentile over the median "
             "of the band just outside its sides (a switched-off display's reflections are "
             "less)",
             0, 255)
      .param(&Params::debug, "debug", "print every judged candidate and why it failed (stderr)")
      .parallel()
      .example(
          "- id: screen\n  type: display_quad\n"
          "  inputs: { lines: segments.lines, image: camera.frame, prior: screen.quad@prev }")
      .check([](const Params& p) {
        return rules::not_above("min_aspect", p.min_aspect, "max_aspect", p.max_aspect);
      })
      .build();
}

namespace {

using screen::Quad;
using screen::unit;

// A line through segments: a point, a unit direction, and the intervals (in t along the
// direction) its segments cover, merged.
struct Line {
  cv::Point2d c, d;
  std::vector<std::pair<double, double>> cover;
  double covered = 0;

  double t(cv::Point2d p) const { return (p - c).dot(d); }
  double distance(cv::Point2d p) const {
    const cv::Point2d r = p - c;
    return std::abs(r.x * d.y - r.y * d.x);
  }
};

// Segments within `merge_px` of a line (both end points) and within kMergeDeg of its direction
// join it, longest first. Segments a few pixels long at the detector's scale have directions
// good to a few degrees only (1 px over 20 px is 2.9 degrees): a display's side, broken into
// pieces by what the display shows, would otherwise become several short lines.
std::vector<Line> merge_lines(const std::vector<cv::Vec4f>& segs, double merge_px) {
  constexpr double kMergeDeg = 5;
  std::vector<const cv::Vec4f*> order;
  for (const auto& s : segs) order.push_back(&s);
  auto len = [](const cv::Vec4f& s) { return std::hypot(s[2] - s[0], s[3] - s[1]); };
  std::sort(order.begin(), order.end(),
            [&](const cv::Vec4f* a, const cv::Vec4f* b) { return len(*a) > len(*b); });
  const double cos_max = std::cos(kMergeDeg * CV_PI / 180);
  std::vector<Line> lines;
  for (const cv::Vec4f* s : order) {
    const cv::Point2d p((*s)[0], (*s)[1]), q((*s)[2], (*s)[3]);
    const cv::Point2d d = unit(q - p);
    if (d == cv::Point2d(0, 0)) continue;
    Line* hit = nullptr;
    for (Line& l : lines)
      if (std::abs(d.dot(l.d)) >= cos_max && l.distance(p) <= merge_px &&
          l.distance(q) <= merge_px) {
        hit = &l;
        break;
      }
    if (!hit) {
      Line l;
      l.c = (p + q) / 2;
      // Horizontal-ish lines point right, vertical-ish ones down.
      l.d = std::abs(d.x) >= std::abs(d.y) ? (d.x < 0 ? -d : d) : (d.y < 0 ? -d : d);
      lines.push_back(l);
      hit = &lines.back();
    }
    double t0 = hit->t(p), t1 = hit->t(q);
    if (t0 > t1) std::swap(t0, t1);
    hit->cover.emplace_back(t0, t1);
  }
  for (Line& l : lines) {
    std::sort(l.cover.begin(), l.cover.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& iv : l.cover)
      if (!merged.empty() && iv.first <= merged.back().second)
        merged.back().second = std::max(merged.back().second, iv.second);
      else
        merged.push_back(iv);
    l.cover = std::move(merged);
    l.covered = 0;
    for (const auto& [t0, t1] : l.cover) l.covered += t1 - t0;
  }
  return lines;
}

struct Candidate {
  Quad q;
  double rank = 0;  // area weighted by closeness to the frame's centre: which ones are judged
  double area = 0;
};

double side_len(const Quad& q, int k) {
  return cv::norm(q[static_cast<size_t>(k)] - q[static_cast<size_t>((k + 1) % 4)]);
}

// The angle between side k and its opposite side (k + 2), degrees: 0 for a rectangle seen
// face-on; perspective makes it grow slowly with the viewing angle.
double opposite_angle_deg(const Quad& q, int k) {
  const cv::Point2d a = unit(cv::Point2d(q[(k + 1) % 4] - q[k]));
  const cv::Point2d b = unit(cv::Point2d(q[(k + 2) % 4] - q[(k + 3) % 4]));  // same direction
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / CV_PI;
}

}  // namespace

void DisplayQuad::process(ProcessContext& ctx) {
  const auto& in = ctx.require<LineSegments>("lines");
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.type() != CV_8UC3 && img.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected 8UC3 or 8UC1, got " + describe_mat(img));
  if (p_.min_aspect > p_.max_aspect)
    throw RuntimeError("min_aspect (" + std::to_string(p_.min_aspect) + ") above max_aspect (" +
                       std::to_string(p_.max_aspect) + ")");
  if (in.image_size.area() && in.image_size != img.size())
    throw RuntimeError("input 'lines' are of a " + std::to_string(in.image_size.width) + "x" +
                       std::to_string(in.image_size.height) + " image, 'image' is " +
                       describe_mat(img));
  cv::Mat grey;
  if (img.type() == CV_8UC3)
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  else
    grey = img;
  screen::DisplayEdgeParams ep;
  ep.step = p_.step;
  ep.dark_frac = p_.dark_frac;
  ep.fit_tol_px = p_.fit_tol_px;
  const screen::DisplayEdges edges(grey, ep);
  const double W = img.cols, H = img.rows;

  // Why a candidate failed, on stderr with `debug` (what a user tuning a scene needs to see).
  auto rejected = [&](const Quad& q, const char* why, double a = 0, double b = 0) {
    if (p_.debug)
      std::fprintf(stderr,
                   "display_quad: frame %lld: (%.0f,%.0f) (%.0f,%.0f) (%.0f,%.0f) (%.0f,%.0f): %s "
                   "%.2f %.2f\n",
                   static_cast<long long>(ctx.frame()), q[0].x, q[0].y, q[1].x, q[1].y, q[2].x,
                   q[2].y, q[3].x, q[3].y, why, a, b);
    return false;
  };
  // Refines q and checks the result; on success `rank` orders it among candidates and `score` is
  // its weakest side's support. tracking: q is the last frame's screen; that it was there is
  // evidence too, so a hand over part of the display costs less support (track_mean_support,
  // two corners).
  auto judge_one = [&](const Quad& q, screen::RefinedQuad& refined_quad, double& rank,
                       double& score, bool tracking, bool sides) {
    Quad& out = refined_quad.corners;
    if (!tracking && !edges.worth_refining(q, 0.3))
      return rejected(q, "no dark-bezel steps along a side");
    // Tracking, a hand over one corner may hide both of its sides there.
    if (!(sides ? edges.refine_sides(q, refined_quad, tracking ? 1 : 0)
                : edges.refine(q, refined_quad, tracking ? 2 : 0)))
      return rejected(q, "no lit edge near a corner");
    const double reach = 0.08 * cv::norm(q[2] - q[0]);
    for (int k = 0; k < 4; ++k)
      if (cv::norm(out[k] - q[k]) > reach || out[k].x < 0 || out[k].y < 0 || out[k].x > W - 1 ||
          out[k].y > H - 1)
        return rejected(q, "refined corner moved too far or left the frame");
    if (!plausible_quad(out, p_.min_width_frac * W / 4))
      return rejected(out, "refined quad not convex or too small");
    const double w = (side_len(out, 0) + side_len(out, 2)) / 2;
    const double h = (side_len(out, 1) + side_len(out, 3)) / 2;
    if (w < p_.min_width_frac * W || w / h < p_.min_aspect || w / h > p_.max_aspect)
      return rejected(out, "width or aspect (w, w/h)", w, w / h);
    const double across = opposite_angle_deg(out, 0), along = opposite_angle_deg(out, 1);
    if (across > p_.max_opposite_deg || along > p_.max_opposite_deg)
      return rejected(out, "opposite sides not parallel (deg)", across, along);
    const screen::QuadEvidence e = edges.evidence(refined_quad);
    // Found anew, every side and every corner must show the display's edge; tracked, a hand in
    // front of the display may hide parts of the sides and two corners.
    const double mean_side = (e.side[0] + e.side[1] + e.side[2] + e.side[3]) / 4;
    std::array<double, 4> corners = e.corner;
    std::sort(corners.begin(), corners.end());
    const double min_side = tracking ? p_.track_side_support : p_.min_side_support;
    const double min_mean = tracking ? p_.track_mean_support : p_.min_mean_support;
    if (e.weakest_side() < min_side || mean_side < min_mean)
      return rejected(out, "side support (weakest, mean)", e.weakest_side(), mean_side);
    if (corners[tracking ? 2 : 0] < p_.min_corner_support)
      return rejected(out, "corner support (weakest, its limit)", corners[0],
                      p_.min_corner_support);
    if (e.interior_std < p_.min_interior_std)
      return rejected(out, "uniform interior (std)", e.interior_std);
    if (e.lit_contrast < p_.min_lit_contrast)
      return rejected(out, "picture not brighter than its bezel (p75 - bezel)", e.lit_contrast);
    score = e.weakest_side();
    rank = quad_area(out) * score * score;
    if (p_.debug)
      rejected(out, "passes (weakest side, picture over bezel)", e.weakest_side(), e.lit_contrast);
    return true;
  };
  // fit: sides (refine_sides), corners (refine), or sides and, when that fails, corners.
  auto judge = [&](const Quad& q, screen::RefinedQuad& refined_quad, double& rank, double& score,
                   bool tracking) {
    if (p_.fit == "corners") return judge_one(q, refined_quad, rank, score, tracking, false);
    if (judge_one(q, refined_quad, rank, score, tracking, true)) return true;
    return p_.fit == "sides_then_corners" &&
           judge_one(q, refined_quad, rank, score, tracking, false);
  };
  auto emit = [&](const Quad& q, double score) {
    ScreenQuad out;
    out.corners = q;
    out.image_size = img.size();
    out.score = score;
    ctx.emit("quad", std::move(out));
  };

  if (const auto* prior = ctx.get<ScreenQuad>("prior")) {
    screen::RefinedQuad out;
    double rank = 0, score = 0;
    if (judge(prior->corners, out, rank, score, true)) {
      emit(out.corners, score);
      return;
    }
  }

  const std::vector<Line> lines = merge_lines(in.lines, p_.merge_px);
  const double cos_tilt = std::cos(p_.max_tilt_deg * CV_PI / 180);
  // A line that could be a display's side has the dark bezel beside most of what its segments
  // cover; the lines of textured walls, wood and pictures mostly do not.
  auto dark_along = [&](const Line& l) {
    constexpr int kProbes = 12;
    int dark = 0;
    for (int i = 0; i < kProbes; ++i) {
      double t = (i + 0.5) / kProbes * l.covered;  // a position within the covered parts
      for (const auto& [t0, t1] : l.cover) {
        if (t <= t1 - t0) {
          dark += edges.dark_beside(l.c + (t0 + t) * l.d, l.d);
          break;
        }
        t -= t1 - t0;
      }
    }
    return dark >= kProbes / 2;
  };
  std::vector<const Line*> hs, vs;
  for (const Line& l : lines) {
    if (!dark_along(l)) continue;
    if (std::abs(l.d.x) >= cos_tilt) hs.push_back(&l);
    if (std::abs(l.d.y) >= cos_tilt) vs.push_back(&l);
  }
  // The most covered lines of each orientation, then ordered by position (top to bottom, left to
  // right) so a pair (i < j) is (top, bottom) or (left, right).
  constexpr size_t kLinesPerOrientation = 24;
  auto keep = [&](std::vector<const Line*>& v, bool horizontal) {
    std::sort(v.begin(), v.end(),
              [](const Line* a, const Line* b) { return a->covered > b->covered; });
    if (v.size() > kLinesPerOrientation) v.resize(kLinesPerOrientation);
    std::sort(v.begin(), v.end(), [&](const Line* a, const Line* b) {
      return horizontal ? a->c.y < b->c.y : a->c.x < b->c.x;
    });
  };
  keep(hs, true);
  keep(vs, false);

  // Every crossing of a near-horizontal with a near-vertical line, once, and whether it lies
  // inside the frame.
  const double margin = 4;
  std::vector<cv::Point2f> at(hs.size() * vs.size());
  std::vector<uint8_t> inside(at.size(), 0);
  for (size_t i = 0; i < hs.size(); ++i)
    for (size_t j = 0; j < vs.size(); ++j)
      if (cv::Point2d p; screen::cross_lines(hs[i]->c, hs[i]->d, vs[j]->c, vs[j]->d, p)) {
        at[i * vs.size() + j] = cv::Point2f(p);
        inside[i * vs.size() + j] =
            p.x >= margin && p.y >= margin && p.x <= W - 1 - margin && p.y <= H - 1 - margin;
      }
  // Coverage between two crossings on a line from cumulative covered lengths: for crossing k of
  // horizontal line h and vertical line v, th/tv[k] is where it lies along h/v and ch/cv_[k] how
  // much of h/v its segments cover up to there.
  auto covered_to = [](const Line& l, double t) {
    double on = 0;
    for (const auto& [t0, t1] : l.cover) on += std::max(0.0, std::min(t1, t) - t0);
    return on;
  };
  std::vector<double> th(at.size()), ch(at.size()), tv(at.size()), cv_(at.size());
  for (size_t i = 0; i < hs.size(); ++i)
    for (size_t j = 0; j < vs.size(); ++j) {
      const size_t k = i * vs.size() + j;
      if (!inside[k]) continue;
      th[k] = hs[i]->t(at[k]), ch[k] = covered_to(*hs[i], th[k]);
      tv[k] = vs[j]->t(at[k]), cv_[k] = covered_to(*vs[j], tv[k]);
    }
  auto coverage = [&](const std::vector<double>& t, const std::vector<double>& c, size_t k0,
                      size_t k1) {
    return std::abs(c[k1] - c[k0]) / std::max(1e-9, std::abs(t[k1] - t[k0]));
  };
  std::vector<Candidate> cands;
  const cv::Point2d centre(W / 2, H / 2);
  const double diag = std::hypot(W, H), min_w = p_.min_width_frac * W;
  // Pairs of lines far enough apart to bound a display: left/right at least min_w apart, top/
  // bottom at least min_w / max_aspect (at the frame's centre).
  std::vector<std::pair<size_t, size_t>> rows, cols;
  for (size_t a = 0; a < hs.size(); ++a)
    for (size_t b = a + 1; b < hs.size(); ++b)
      if (hs[b]->c.y - hs[a]->c.y >= 0.5 * min_w / p_.max_aspect) rows.emplace_back(a, b);
  for (size_t c = 0; c < vs.size(); ++c)
    for (size_t d = c + 1; d < vs.size(); ++d)
      if (vs[d]->c.x - vs[c]->c.x >= 0.5 * min_w) cols.emplace_back(c, d);
  const size_t nv = vs.size();
  for (const auto& [a, b] : rows)
    for (const auto& [c, d] : cols) {
      const size_t ktl = a * nv + c, ktr = a * nv + d, kbr = b * nv + d, kbl = b * nv + c;
      if (!inside[ktl] || !inside[ktr] || !inside[kbr] || !inside[kbl]) continue;
      const cv::Point2f &tl = at[ktl], &tr = at[ktr], &br = at[kbr], &bl = at[kbl];
      // Width and height along the axes: within max_tilt_deg of them, close enough to filter.
      const double w = 0.5 * (tr.x - tl.x + br.x - bl.x), h = 0.5 * (bl.y - tl.y + br.y - tr.y);
      if (w < min_w || h <= 0 || w < p_.min_aspect * h || w > p_.max_aspect * h) continue;
      if (coverage(th, ch, ktl, ktr) < p_.min_coverage ||
          coverage(th, ch, kbl, kbr) < p_.min_coverage ||
          coverage(tv, cv_, ktl, kbl) < p_.min_coverage ||
          coverage(tv, cv_, ktr, kbr) < p_.min_coverage)
        continue;
      const Quad q{tl, tr, br, bl};
      if (!plausible_quad(q, 8)) continue;
      const cv::Point2d mid =
          (cv::Point2d(tl) + cv::Point2d(tr) + cv::Point2d(br) + cv::Point2d(bl)) / 4;
      const double area = quad_area(q);
      cands.push_back({q, area * (1 - cv::norm(mid - centre) / diag), area});
    }
  const size_t n = std::min(cands.size(), static_cast<size_t>(p_.candidates));
  std::partial_sort(cands.begin(), cands.begin() + static_cast<std::ptrdiff_t>(n), cands.end(),
                    [](const Candidate& a, const Candidate& b) { return a.rank > b.rank; });
  // Judged largest first; a refined side moves at most 8 % of the diagonal, so a candidate
  // whose area grown by that cannot beat the best so far is not judged.
  std::sort(cands.begin(), cands.begin() + static_cast<std::ptrdiff_t>(n),
            [](const Candidate& a, const Candidate& b) { return a.area > b.area; });
  std::optional<screen::RefinedQuad> best;
  double best_rank = 0, best_score = 0;
  for (size_t i = 0; i < n; ++i) {
    if (cands[i].area * 1.35 <= best_rank) break;
    screen::RefinedQuad out;
    double rank = 0, score = 0;
    if (judge(cands[i].q, out, rank, score, false) && rank > best_rank)
      best = out, best_rank = rank, best_score = score;
  }
  if (best) emit(best->corners, best_score);
}

HF_REGISTER_NODE(DisplayQuad)

}  // namespace hf::nodes
