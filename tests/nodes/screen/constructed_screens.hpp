// Constructed frames of displays for the screen tests: drawn at 4x and shrunk, with known
// lit-area corners.
#pragma once

#include <array>
#include <opencv2/imgproc.hpp>

namespace screen_test {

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
inline Quad grown(const Quad& q, float px) {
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
inline cv::Mat laptop_scene(const Quad& lit, bool with_second_display = true) {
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

inline const Quad kLit = {cv::Point2f(187.3f, 160.6f), cv::Point2f(612.8f, 156.2f),
                          cv::Point2f(615.4f, 402.7f), cv::Point2f(184.9f, 405.1f)};

}  // namespace screen_test
