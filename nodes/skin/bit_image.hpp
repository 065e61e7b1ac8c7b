// Binary images as bit rows (64 pixels a word) and their morphology, shared by skin_mask's clean-up
// (binary_open_close) and adapt's samples (skin_adapt.cpp). Each operation gives OpenCV's result
// bit for bit (tests/nodes/skin/skin_test.cpp): cv::morphologyEx, cv::erode/dilate, cv::fillPoly.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace hf::nodes {

// Row y is words [y * stride, (y + 1) * stride), one guard word on each side holding the border
// value, bit i of data word k = pixel 64 (k - 1) + i.
struct BitImage {
  int rows = 0, cols = 0, words = 0, stride = 0;
  std::vector<uint64_t> bits;
  BitImage(int r, int c, uint64_t fill)
      : rows(r), cols(c), words((c + 63) / 64), stride(words + 2), bits(size_t(r) * stride, fill) {}
  uint64_t* row(int y) { return bits.data() + size_t(y) * stride; }
  const uint64_t* row(int y) const { return bits.data() + size_t(y) * stride; }
};

// An 8UC1 image (non-zero = set) into b (of its size), and back as 0/255 into m (allocated).
void pack(const cv::Mat& m, BitImage& b);
void unpack(const BitImage& b, cv::Mat& m);
// The data bits of a row's last word.
uint64_t tail_mask(const BitImage& im);
// The guard words and the bits past the last column set to the next operation's neutral value:
// ones before an erosion, zeros before a dilation.
void set_border(BitImage& im, bool ones);
// Erosion (Dilate = false) or dilation by a (2 r + 1)-square, r < 64, into dst: cv::erode/dilate
// with the default border (set_border first).
template <bool Dilate>
void square_bits(const BitImage& src, BitImage& dst, int r);
// cv::fillPoly (LINE_8, no shift) of the closed polygon `pts` into b (all zeros) when its steps
// are unit ones and its points lie in the image; false (b untouched) otherwise.
bool fill_unit_polygon(const std::vector<cv::Point>& pts, BitImage& b);
// The number of set pixels.
double count_bits(const BitImage& im);
// Opening with an open_px ellipse, then closing with a close_px ellipse (<= 1 = skip), on a
// bit-packed copy of `mask` (non-zero = set): morphologyEx's result with its default border.
cv::Mat binary_open_close(const cv::Mat& mask, int open_px, int close_px);
// The same into `out` (0/255, 8UC1): allocated unless it has the mask's size already (e.g. a
// window of a larger image, written in place).
void binary_open_close(const cv::Mat& mask, int open_px, int close_px, cv::Mat& out);

}  // namespace hf::nodes
