// The edges of a lit display, measured on grey-level profiles across a quadrilateral's sides:
// where each side of the lit picture area lies (refine), and how convincingly a quadrilateral
// is a display's picture area (verify). Used by display_quad; no node of its own.
//
// What a display's side looks like, from outside to inside: the background, the device's outline
// (lid, frame), a thin dark bezel, then the picture. The picture may be dark too (dark wallpaper
// or windows reaching the edge), so a side is judged sample by sample along its length:
//   - lit: the picture just inside is brighter than the darkest point just outside (the bezel)
//     by `step` grey levels, or
//   - outline: the bezel is dark and the device's outline just beyond it is brighter than the
//     bezel by `outline_factor` x `step`;
// and, either way, the bezel is dark for this image: at most `dark_level` (the image's 5th
// percentile plus `dark_frac` of the way to its median, plus 4). A textured region (a picture on
// a second monitor, a wall) has random steps but rarely a dark bezel along a straight line.
#pragma once

#include <array>
#include <opencv2/core.hpp>

namespace hf::screen {

using Quad = std::array<cv::Point2f, 4>;  // TL, TR, BR, BL (image y down: clockwise)

struct DisplayEdgeParams {
  double step = 6;            // grey levels of a lit or outline step
  double outline_factor = 3;  // an outline step is this many `step`s
  double dark_frac = 0.5;     // the bezel's darkness: fraction of the way from p5 to the median
  double corner_frac = 0.35;  // refine: the part of each side next to a corner that gives its line
  double search_in_frac = 0.06;  // refine: search this fraction of the other side inwards (chins)
  double search_out_px = 5;      // refine: and this far outwards
  double fit_tol_px = 1.2;       // refine_sides: a stretch on the fitted edge is this close to it
};

// A refined quadrilateral: the corners and each side's bow (px towards the inside at the
// side's middle; lens distortion bends a display's sides by a few pixels).
struct RefinedQuad {
  Quad corners{};
  std::array<double, 4> bow{};
};

// How well a quadrilateral's sides look like a display's, each in [0, 1].
struct QuadEvidence {
  std::array<double, 4> side{};  // supported fraction along each side (TL-TR, TR-BR, BR-BL, BL-TL)
  std::array<double, 4>
      corner{};             // weakest supported fraction of the 9 % of a side next to a corner
  double interior_std = 0;  // grey-level spread of the picture area (a display shows something)
  // The picture's brightness against its bezel's: the 75th percentile of the picture area's
  // samples minus the median of the bezel just outside the sides (a lit display's picture is
  // brighter than its bezel over much of it; a switched-off one's is not, reflections aside).
  double lit_contrast = 0;
  double weakest_side() const;
  double weakest_corner() const;
};

class DisplayEdges {
 public:
  // `grey`: CV_8UC1, kept by reference for the object's lifetime.
  DisplayEdges(const cv::Mat& grey, const DisplayEdgeParams& p);
  // Moves each side of `q` onto the lit picture's edge: per corner, the profile across each of
  // its two sides (median over the `corner_frac` of the side next to it) gives the darkest point
  // (the bezel) and the first step of `step` inwards from it; the half-way crossing of that
  // step, to a fraction of a pixel, is where the side lies there, and the corner is where the
  // two local lines cross (lens distortion bends long sides, so each corner has its own lines).
  // False when a step is missing at more than `may_miss` of the 8 places (where one is missing
  // q's own line stays) or the lines do not cross. The middle fifth of each side, measured the
  // same way, gives its bow (0 where it shows no step).
  bool refine(const Quad& q, RefinedQuad& out, int may_miss = 0) const;
  // The same from whole sides: the lit edge's offset measured the same way on each of 8
  // stretches of a side (median profiles), and the gently bowed curve (offset linear along the
  // side plus a bow, the bow at most 2 % of the side + 2 px) that most of them lie on within
  // `fit_tol_px`, tried through every three of them. A side is found when half its stretches,
  // some in each half, lie on one curve: dark content or a hand over parts of the edge, or a
  // window's edge crossing it, then do not move it. The corners are where the curves' chords
  // cross. False when more than `may_miss` sides are not found (q's own side is kept there).
  bool refine_sides(const Quad& q, RefinedQuad& out, int may_miss = 0) const;
  // Support along each side follows its bow.
  QuadEvidence evidence(const RefinedQuad& q) const;
  // A cheap first look before refine: on every side, at least `min_fraction` of 10 positions
  // show a dark point within 6 px of the side with a step of `step` inwards of it. Candidates
  // whose sides are a few pixels off the picture's edge still pass; most wrong ones do not.
  bool worth_refining(const Quad& q, double min_fraction) const;
  double dark_level() const { return dark_level_; }
  // True when the image is at most dark_level() within 5 px of point p on either side of a
  // line of direction d (a display's side always has its bezel next to it).
  bool dark_beside(cv::Point2d p, cv::Point2d d) const;

 private:
  double sample(double x, double y) const;
  // Bilinear, for 0 <= x < cols - 1, 0 <= y < rows - 1 (inline: the profiles' inner loop).
  double sample_inside(double x, double y) const {
    const int xi = static_cast<int>(x), yi = static_cast<int>(y);
    const float fx = static_cast<float>(x - xi), fy = static_cast<float>(y - yi);
    const uchar* r0 = grey_.ptr<uchar>(yi) + xi;
    const uchar* r1 = r0 + grey_.step[0];
    const float top = r0[0] + fx * (r0[1] - r0[0]), bottom = r1[0] + fx * (r1[1] - r1[0]);
    return top + fy * (bottom - top);
  }
  // Fraction of n positions t in [t0, t1] along a->b whose profile supports a display side.
  double support(cv::Point2d a, cv::Point2d b, double bow, double t0, double t1, int n) const;
  // The lit edge's offset (px along the inward normal of a->b) across the part [t0, t1] of the
  // side (the median of `samples` positions along it at each offset); false when there is no
  // step.
  bool edge_offset(cv::Point2d a, cv::Point2d b, double t0, double t1, double inward_px,
                   double& offset, int samples = 16) const;
  const cv::Mat& grey_;
  DisplayEdgeParams p_;
  double dark_level_ = 0;
};

// v / |v| (0 for the zero vector).
cv::Point2d unit(cv::Point2d v);

// Where the lines p1 + s d1 and p2 + t d2 cross; false when they are (nearly) parallel.
bool cross_lines(cv::Point2d p1, cv::Point2d d1, cv::Point2d p2, cv::Point2d d2, cv::Point2d& out);

}  // namespace hf::screen
