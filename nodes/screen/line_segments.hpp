// line_segments: straight line segments of an image by OpenCV contrib's FastLineDetector (Lee et
// al., "Outdoor place recognition in urban environments using straight lines", 2014) on a copy
// downscaled `scale` times: the long edges of a display survive the downscale and the detector's
// cost falls with the pixel count (on the 800x600 ESP32 frames full-frame HoughLinesP took
// ~11.5 ms on their dense edges). The input of display_quad, the candidate-quadrilateral stage of
// the screen chain; replaces canny_edges + hough_lines of the seed's chain (002_..., Sec. II-C).
// Segments are returned in the input image's pixel coordinates.
//
// With a region (the last frame's screen, feedback @prev) only its box grown by
// `search_margin_frac` is searched.
//
// Inputs: image (Mat 8UC3 BGR or 8UC1), region (optional ScreenQuad)
// Outputs: lines (LineSegments)
// Parameters: scale, min_length_px, canny_low, canny_high, search_margin_frac
//
//   - id: segments
//     type: line_segments
//     inputs: { image: camera.frame, region: screen.quad@prev }
//     params: { scale: 4 }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct LineSegmentsParams {
  int scale = 4;
  double min_length_px = 32;
  double canny_low = 20, canny_high = 40;
  double search_margin_frac = 0.25;
};

class LineSegmentsNode final : public Node {
 public:
  using Params = LineSegmentsParams;
  static NodeSpec spec();
  explicit LineSegmentsNode(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
