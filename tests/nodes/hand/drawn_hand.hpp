// A drawn hand for the Lack 2014 node tests: a palm disc, five round-capped finger strokes fanned
// upwards and a forearm leaving the image at the bottom, at a known depth, so every stage has a
// known answer (palm centre, tip positions, clusters).
#pragma once

#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "nodes/hand/lack_types.hpp"

namespace hf::lack::test {

struct DrawnHand {
  cv::Point2f palm{160, 200};
  float palm_radius = 30;
  std::array<cv::Point2f, 5> base, tip;  // finger stroke ends; the true tip is 5 px beyond
  std::array<cv::Point2f, 5> true_tip;
  cv::Mat mask;   // 8UC1 320x320
  cv::Mat depth;  // 16UC1 mm: the hand at 700, background 1500
};

// Fingers at image angles (degrees, 0 = right, -90 = up); `present[i]` false leaves finger i out.
inline DrawnHand draw_hand(std::array<bool, 5> present = {true, true, true, true, true}) {
  DrawnHand h;
  h.mask = cv::Mat::zeros(320, 320, CV_8UC1);
  cv::circle(h.mask, h.palm, cvRound(h.palm_radius), cv::Scalar(255), cv::FILLED);
  cv::rectangle(h.mask, cv::Point(140, 200), cv::Point(180, 319), cv::Scalar(255), cv::FILLED);
  const double angle[5] = {-165, -125, -95, -65, -40};
  const double length[5] = {40, 55, 60, 55, 45};
  for (int i = 0; i < 5; ++i) {
    const double a = angle[i] * CV_PI / 180;
    const cv::Point2f d(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
    h.base[i] = h.palm + d * (h.palm_radius - 4);
    h.tip[i] = h.palm + d * static_cast<float>(h.palm_radius + length[i]);
    h.true_tip[i] = h.tip[i] + d * 5.0f;
    if (present[i]) cv::line(h.mask, h.base[i], h.tip[i], cv::Scalar(255), 10, cv::LINE_8);
  }
  h.depth = cv::Mat(h.mask.size(), CV_16UC1, cv::Scalar(1500));
  h.depth.setTo(700, h.mask);
  return h;
}

inline HandSegment segment_of(const DrawnHand& h) {
  HandSegment s;
  s.mask = h.mask;
  s.seed = h.palm;
  s.radius_px = 1000;  // no disc cut in the drawn scene
  s.depth_mm = 700;
  return s;
}

inline PalmCircle palm_of(const DrawnHand& h) {
  return {h.palm, h.palm_radius, 700};
}

}  // namespace hf::lack::test
