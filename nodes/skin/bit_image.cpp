#include "nodes/skin/bit_image.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/error.hpp"

namespace hf::nodes {

namespace {

// Row y of b from n bytes (non-zero = set).
void pack_row(const uint8_t* s, int n, BitImage& b, int y) {
  constexpr uint64_t kLow7 = 0x7F7F7F7F7F7F7F7FULL, kHigh = 0x8080808080808080ULL;
  uint64_t* r = b.row(y);
  for (int k = 0; k < b.words; ++k) {
    uint64_t w = 0;
    const int x0 = 64 * k, x1 = std::min(n, x0 + 64);
    int x = x0;
#if CV_SIMD128
    const cv::v_uint8x16 zero = cv::v_setzero_u8();
    for (; x + 16 <= x1; x += 16)
      w |= uint64_t(cv::v_signmask(cv::v_load(s + x) != zero)) << (x - x0);
#endif
    for (; x + 8 <= x1; x += 8) {
      uint64_t v;
      std::memcpy(&v, s + x, 8);
      const uint64_t nz = ((((v & kLow7) + kLow7) | v) & kHigh) >> 7;  // 1 per non-zero byte
      w |= ((nz * 0x0102040810204080ULL) >> 56) << (x - x0);           // byte i -> bit i
    }
    for (; x < x1; ++x) w |= uint64_t(s[x] != 0) << (x - x0);
    r[k + 1] = w;
  }
}

// One erosion (Dilate = false) or dilation with `kernel` (8UC1, anchor at its centre, each row
// one run of ones or empty), OpenCV's semantics: dst(x, y) = min/max over the kernel's ones of
// src(x + i - ax, y + j - ay), pixels outside the image neutral (255 for erode, 0 for dilate).
// Horizontal pass: per distinct row run, the AND (OR) of the shifted source, each run built from
// the widest run it contains (the ellipse's runs are nested: one shift per column offset); vertical
// pass: the AND (OR) of the kernel rows' runs. Built twice, for AVX2 and the baseline (GCC's
// target_clones picks one when the program loads): the long loops vectorise 4 words a step.
// Clang 14 (the fuzz build) has no target_clones on templates: there only the baseline.
#if defined(__clang__)
#define HF_AVX2_CLONES
#else
#define HF_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif
template <bool Dilate>
HF_AVX2_CLONES void morph_bits(const BitImage& src, BitImage& dst, const cv::Mat& kernel) {
  constexpr uint64_t kFill = Dilate ? 0 : ~uint64_t(0);
  const auto op = [](uint64_t a, uint64_t b) { return Dilate ? a | b : a & b; };
  const int ax = kernel.cols / 2, ay = kernel.rows / 2;
  struct Span {
    int from, to;   // column offsets relative to the anchor
    int base = -1;  // index of the widest earlier span inside this one, -1 = none
  };
  std::vector<Span> spans;
  std::vector<std::pair<int, int>> rows;  // (kernel row offset, span index)
  for (int j = 0; j < kernel.rows; ++j) {
    const uint8_t* k = kernel.ptr<uint8_t>(j);
    int from = -1, to = -1;
    for (int i = 0; i < kernel.cols; ++i)
      if (k[i]) {
        if (from < 0) from = i;
        to = i;
      }
    if (from < 0) continue;
    from -= ax, to -= ax;
    size_t s = 0;
    while (s < spans.size() && (spans[s].from != from || spans[s].to != to)) ++s;
    if (s == spans.size()) spans.push_back({from, to});
    rows.emplace_back(j - ay, static_cast<int>(s));
  }
  CV_Assert(!spans.empty());  // an elliptic kernel has ones
  // Order by width so that a span's base comes before it.
  std::vector<int> order(spans.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return spans[a].to - spans[a].from < spans[b].to - spans[b].from;
  });
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      const Span &in = spans[order[j]], &out = spans[order[i]];
      if (in.from >= out.from && in.to <= out.to) spans[order[i]].base = order[j];
    }
  // Both passes run over the whole image as one array of rows * stride words (the guard words
  // too: they get meaningless values, which set_border replaces before the next operation), so
  // each loop is long and vectorises, where per-row loops of a few words cost their overhead.
  const size_t n = src.bits.size(), stride = size_t(src.stride);
  const uint64_t* c = src.bits.data();
  // Every word is written before it is read: no zero-filling.
  const std::unique_ptr<uint64_t[]> h(new uint64_t[spans.size() * n]);
  const auto plane = [&](int s) { return h.get() + size_t(s) * n; };
  for (int s : order) {
    const Span& sp = spans[s];
    uint64_t* __restrict o = plane(s);
    if (sp.base >= 0) {
      std::copy_n(plane(sp.base), n, o);
    } else {
      std::fill_n(o, n, kFill);
    }
    for (int dx = sp.from; dx <= sp.to; ++dx) {  // the offsets not in the base yet
      if (sp.base >= 0 && dx >= spans[sp.base].from && dx <= spans[sp.base].to) continue;
      // Pixel x + dx for the 64 pixels of each word (|dx| < 64; the guard words hold the border).
      if (dx > 0) {
        for (size_t i = 0; i + 1 < n; ++i) o[i] = op(o[i], (c[i] >> dx) | (c[i + 1] << (64 - dx)));
      } else if (dx < 0) {
        for (size_t i = 1; i < n; ++i) o[i] = op(o[i], (c[i] << -dx) | (c[i - 1] >> (64 + dx)));
      } else {
        for (size_t i = 0; i < n; ++i) o[i] = op(o[i], c[i]);
      }
    }
  }
  uint64_t* __restrict out = dst.bits.data();
  std::fill_n(out, n, kFill);
  for (const auto& [dy, s] : rows) {  // rows outside the image: neutral
    const int y0 = std::max(0, -dy), y1 = std::min(src.rows, src.rows - dy);
    if (y0 >= y1) continue;  // the kernel row lies outside the image for every row
    const uint64_t* v = plane(s) + dy * static_cast<std::ptrdiff_t>(stride);
    for (size_t i = size_t(y0) * stride; i < size_t(y1) * stride; ++i) out[i] = op(out[i], v[i]);
  }
}

// The opening and closing of binary_open_close on a packed image, in place (b: scratch).
void open_close_bits(BitImage& a, BitImage& b, int open_px, int close_px) {
  const auto step = [&](int px, bool dilate) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {px, px});
    set_border(a, !dilate);
    if (dilate) {
      morph_bits<true>(a, b, k);
    } else {
      morph_bits<false>(a, b, k);
    }
    std::swap(a, b);
  };
  if (open_px > 1) {
    step(open_px, false);
    step(open_px, true);
  }
  if (close_px > 1) {
    step(close_px, true);
    step(close_px, false);
  }
}

void check_kernels(int open_px, int close_px) {
  if (std::max(open_px, close_px) > 127)  // the shifts reach one word to either side
    throw ConfigError("skin_mask: open_px/close_px above 127");
}

// Sets pixels x0..x1 of row y.
void set_run(BitImage& b, int y, int x0, int x1) {
  uint64_t* r = b.row(y) + 1;
  for (int k = x0 >> 6; k <= x1 >> 6; ++k) {
    const int lo = std::max(x0 - 64 * k, 0), hi = std::min(x1 - 64 * k, 63);
    r[k] |= (~uint64_t(0) >> (63 - hi)) & (~uint64_t(0) << lo);
  }
}

}  // namespace

void pack(const cv::Mat& m, BitImage& b) {
  for (int y = 0; y < m.rows; ++y) pack_row(m.ptr<uint8_t>(y), m.cols, b, y);
}

void unpack(const BitImage& b, cv::Mat& m) {
  static const std::array<uint64_t, 256> kBytes = [] {
    std::array<uint64_t, 256> t{};
    for (int v = 0; v < 256; ++v)
      for (int i = 0; i < 8; ++i)
        if (v >> i & 1) t[v] |= uint64_t(0xFF) << (8 * i);
    return t;
  }();
  for (int y = 0; y < b.rows; ++y) {
    const uint64_t* r = b.row(y);
    uint8_t* d = m.ptr<uint8_t>(y);
    int x = 0;
    for (; x + 8 <= b.cols; x += 8) {
      const uint64_t v = kBytes[(r[1 + (x >> 6)] >> (x & 63)) & 0xFF];
      std::memcpy(d + x, &v, 8);
    }
    for (; x < b.cols; ++x) d[x] = (r[1 + (x >> 6)] >> (x & 63)) & 1 ? 255 : 0;
  }
}

// The data bits of a row's last word.
uint64_t tail_mask(const BitImage& im) {
  const int tail = im.cols - 64 * (im.words - 1);
  return tail == 64 ? ~uint64_t(0) : (uint64_t(1) << tail) - 1;
}

// Bits beyond the last column and guard words must hold the neutral value of the next operation:
// all ones before an erosion, zeros before a dilation.
void set_border(BitImage& im, bool ones) {
  const uint64_t fill = ones ? ~uint64_t(0) : 0, tail = tail_mask(im);
  for (int y = 0; y < im.rows; ++y) {
    uint64_t* r = im.row(y);
    r[0] = r[im.words + 1] = fill;
    r[im.words] = (r[im.words] & tail) | (fill & ~tail);
  }
}

// morph_bits with the (2 r + 1)-square (r < 64: the shifts reach one word to either side).
template <bool Dilate>
void square_bits(const BitImage& src, BitImage& dst, int r) {
  CV_Assert(r >= 0 && r < 64);
  morph_bits<Dilate>(src, dst, cv::Mat::ones(2 * r + 1, 2 * r + 1, CV_8UC1));
}

// cv::fillPoly's result (LINE_8, no shift) for the closed polygon `pts` into `b` (all zeros),
// when its steps (the last to the first too) are unit ones (|dx|, |dy| <= 1) and its points lie
// in the image; false (b untouched) otherwise. fillPoly draws each step's line (here: its two
// points) and fills each row between the pairs of its edges' sorted x's, an edge per step with
// dy != 0, starting on the upper point's row at that point's x and ending there (one row): the
// x's are the upper points' exactly, no rounding.
bool fill_unit_polygon(const std::vector<cv::Point>& pts, BitImage& b) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> start(b.rows + 1, 0);        // edges of row y: xs[start[y], start[y + 1])
  for (int i = 0, j = n - 1; i < n; j = i++) {  // the step from pts[j] to pts[i]
    const cv::Point a = pts[i], c = pts[j];
    if (a.x < 0 || a.y < 0 || a.x >= b.cols || a.y >= b.rows) return false;
    if (std::abs(c.x - a.x) > 1 || std::abs(c.y - a.y) > 1) return false;
    if (c.y != a.y) ++start[std::min(a.y, c.y) + 1];
  }
  for (int y = 0; y < b.rows; ++y) start[y + 1] += start[y];
  std::vector<int> xs(start[b.rows]), next(start.begin(), start.end() - 1);
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const cv::Point a = pts[i], c = pts[j];
    if (c.y != a.y) xs[next[std::min(a.y, c.y)]++] = a.y < c.y ? a.x : c.x;
  }
  if (xs.size() >= 2)  // fillPoly fills nothing with fewer than two edges
    for (int y = 0; y < b.rows; ++y) {
      const auto first = xs.begin() + start[y], last = xs.begin() + start[y + 1];
      std::sort(first, last);  // an even count: the polygon is closed
      for (auto e = first; e + 1 < last; e += 2) set_run(b, y, e[0], e[1]);
    }
  for (const cv::Point& q : pts) b.row(q.y)[1 + (q.x >> 6)] |= uint64_t(1) << (q.x & 63);
  return true;
}

// The set pixels of a bit image.
double count_bits(const BitImage& im) {
  const uint64_t tail = tail_mask(im);
  double n = 0;
  for (int y = 0; y < im.rows; ++y) {
    const uint64_t* r = im.row(y) + 1;
    int k = 0;
    for (; k + 1 < im.words; ++k) n += std::popcount(r[k]);
    n += std::popcount(r[k] & tail);
  }
  return n;
}

cv::Mat binary_open_close(const cv::Mat& mask, int open_px, int close_px) {
  cv::Mat out;
  binary_open_close(mask, open_px, close_px, out);
  return out;
}

void binary_open_close(const cv::Mat& mask, int open_px, int close_px, cv::Mat& out) {
  CV_Assert(mask.type() == CV_8UC1);
  if (open_px <= 1 && close_px <= 1) {
    out.create(mask.size(), CV_8UC1);
    cv::compare(mask, 0, out, cv::CMP_NE);
    return;
  }
  check_kernels(open_px, close_px);
  BitImage a(mask.rows, mask.cols, 0), b(mask.rows, mask.cols, 0);
  pack(mask, a);
  open_close_bits(a, b, open_px, close_px);
  out.create(mask.size(), CV_8UC1);
  unpack(a, out);
}

template void square_bits<false>(const BitImage&, BitImage&, int);
template void square_bits<true>(const BitImage&, BitImage&, int);

}  // namespace hf::nodes
