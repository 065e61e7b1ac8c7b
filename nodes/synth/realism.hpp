// How skin-like the synthetic colour frames are, beside real images with hand masks: the share of
// hand pixels and of background pixels inside the documented YCbCr skin rule
// (77 <= Cb <= 127, 133 <= Cr <= 173, the AR paper's Eq. 1), median over images, and the share of
// background pixels that are skin-like *and* lie in large connected regions (>= 1 % of the image),
// which a "largest skin blob" rule cannot discard as small distractors.
//
// `handflow synth-realism [--data DIR] [--frames N] [--seed S] [--clutter C]` prints the table;
// DIR defaults to $HANDFLOW_DATA, else ../shared/data (the real images are
// DIR/hands/skin-masks/{rgb,mask}).
#pragma once

#include <iosfwd>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace hf::synth {

struct SkinFractions {
  double hand = 0, background = 0, background_large = 0;
};
// `mask`: non-zero on hand pixels.
SkinFractions skin_fractions(const cv::Mat& bgr, const cv::Mat& mask);
// 255 where a pixel is inside the skin rule.
cv::Mat skin_rule_mask(const cv::Mat& bgr);

struct RealismRow {
  std::string source;
  int images = 0;
  SkinFractions median;
};

struct RealismOptions {
  std::string data_dir;  // empty: $HANDFLOW_DATA or ../shared/data
  int frames = 40;       // synthetic frames per sensor
  int64_t seed = 1;
  double clutter = 0.5;
  int max_real_images = 0;  // 0 = all
};

std::vector<RealismRow> measure_realism(const RealismOptions& opt);
void print_realism(const std::vector<RealismRow>& rows, std::ostream& out);
// `handflow synth-realism ARGS...` (nodes/synth/synth_commands.cpp defines the arguments): the
// report on `out`; returns an exit code (0 ok, 2 bad arguments, on stderr).
int realism_report(const std::vector<std::string>& args, std::ostream& out);

}  // namespace hf::synth
