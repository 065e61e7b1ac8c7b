// stereo_rectify: undistortion + rectification of one view of the stereo pair (Ng, Tan, Wong,
// 000_..., Sec. III-A, Fig. 2): remap with maps computed once at open() from the calibration
// (initUndistortRectifyMap with M/D and R1,P1 for the left or R2,P2 for the right camera). One
// instance per view, so the two views run in parallel.
// interpolation: linear (colour images; 8UC3 goes through BilinearRemap below, cv::remap's result
// bit for bit at ~2.5x its speed) or nearest (a 1-channel mask thresholded on the raw view, with
// the maps rounded to the nearest pixel, so the mask stays binary; one gather per pixel). Note:
// thresholding the raw view and rectifying the mask is not the same as thresholding the
// rectified view: bilinear interpolation averages up to four noisy pixels, nearest keeps the
// noise, so on the synthetic palm_pose views the mask loses shaded skin (about 8% of the hand's
// pixels, holes across the wrist) and the graph's detection falls from 0.83 to 0.34; the graph
// rectifies colour.
//
// track (optional, HandContour: this view's hand_contour.contour@prev): only the window around
// the hand found in the previous frame is rectified (its bounding box + track_margin_px, see
// track_window()), the rest of the output is 0; no hand there = the whole view. The window's
// pixels are the full rectification's bit for bit. For views whose rectified image is only
// searched for the hand (the right view of ng2014_stereo_ar.yaml; the left one is also drawn on),
// with skin_mask's and hand_contour's `track` on the same window. The windowed outputs (linear,
// 8UC3) come from WindowBuffers: a released image is reused and only what the last window
// leaves is cleared.
//
// Inputs: image (Mat 8UC3 or 8UC1, the calibrated size), track (HandContour, optional)
// Outputs: image (Mat, same type, rectified)
// Parameters: calibration (OpenCV YAML, see calibration_file.hpp for how it is found), view,
//   interpolation, track_margin_px
//
//   - id: rect_left
//     type: stereo_rectify
//     inputs: { image: camera.left }
//     params: { calibration: stereo_rig.yml, view: left }
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/node.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

// cv::remap(in, out, map1, map2, INTER_LINEAR, BORDER_CONSTANT) of an 8UC3 image with fixed-point
// maps (CV_16SC2 + CV_16UC1), bit for bit, in a fraction of its time: per output pixel the byte
// offset of its top-left tap and its fraction are precomputed by build(), the two tap rows are
// read 8 bytes at a time and weighted in 16-bit vector arithmetic, two pixels per AVX2 instruction;
// pixels with a tap outside the image take the per-tap path (outside taps = 0). AVX2 is checked
// at run time (the build targets the baseline); without it, and for images of 4 MB and more,
// apply() is cv::remap (the 128-bit variant measured no faster than OpenCV's own).
class BilinearRemap {
 public:
  void build(const cv::Mat& map1, const cv::Mat& map2);
  // roi: only the output pixels inside it (the rest of `out` is 0); empty = all.
  // keep_outside: `out` is allocated (the view's size, 8UC3) and its pixels outside roi stay as
  // they are (0 already, from WindowBuffers): only the window is written.
  void apply(const cv::Mat& in, cv::Mat& out, cv::Rect roi = {}, bool keep_outside = false) const;

 private:
  // Per pixel, the top-left tap's byte offset << 10 | the map's fraction index (32 ty + tx):
  // with weight_, 8 bytes per pixel to read. Offset kGeneral: the per-tap path. Images of
  // 4 MB and more (offsets beyond 22 bits) go to cv::remap.
  static constexpr uint32_t kGeneral = (1u << 22) - 1;
  cv::Mat map1_, map2_;
  cv::Size size_;
  bool packed_ = false;
  std::vector<uint32_t> tap_;
  // Per pixel the bilinear weights' bytes 32 - tx, tx, 32 - ty, ty (the vector code's operands).
  // Derivable from tap_'s fraction, but reading them measured ~10% faster than computing them.
  std::vector<uint32_t> weight_;
  // The maximal runs [begin, end) of row-major pixels whose taps are all inside.
  std::vector<std::pair<size_t, size_t>> runs_;
};

struct StereoRectifyParams {
  std::string calibration = "stereo_rig.yml";
  std::string view = "left";
  std::string interpolation = "linear";
  int track_margin_px = 32;
};

class StereoRectify final : public Node {
 public:
  using Params = StereoRectifyParams;
  static NodeSpec spec();
  explicit StereoRectify(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  cv::Mat map1_, map2_;
  std::vector<int32_t> source_;  // nearest: the source pixel of each output pixel, -1 = outside
  BilinearRemap remap_;          // linear, 8UC3
  WindowBuffers buffers_;        // linear, 8UC3, with a track window
  cv::Size size_;
};

}  // namespace hf::nodes
