#include "nodes/skin/skin_mask.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>
#ifdef __x86_64__
#include <immintrin.h>
#endif

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

NodeSpec SkinMask::spec() {
  return SpecBuilder<SkinMask>("skin_mask", "skin")
      .summary("YCbCr skin threshold (eq. (1)) with morphological opening and closing.")
      .reference("Ng, Tan, Wong, Sec. III-B, eq. (1)")
      .input<cv::Mat>("image",
                      "8UC3 BGR image, or an 8UC1 mask thresholded already (clean-up only)")
      .optional_input<HandContour>(
          "track", "the previous frame's hand (hand_contour.contour@prev): segment only around it")
      .output<cv::Mat>("mask", "8UC1 skin mask (255 = skin; 0 outside the track window)")
      .param(&Params::cb_min, "cb_min", "lowest skin Cb", 0, 255)
      .param(&Params::cb_max, "cb_max", "highest skin Cb", 0, 255)
      .param(&Params::cr_min, "cr_min", "lowest skin Cr", 0, 255)
      .param(&Params::cr_max, "cr_max", "highest skin Cr", 0, 255)
      .param(&Params::adapt, "adapt",
             "track: also skin where the previous hand's CrCb histogram outweighs its "
             "surroundings' (within the loose box below)")
      .param(&Params::adapt_inner_px, "adapt_inner_px",
             "adapt: the hand sample is the previous contour eroded by this (px)", 0, 50)
      .param(&Params::adapt_outer_px, "adapt_outer_px",
             "adapt: the background sample starts this far outside the previous contour (px)", 0,
             50)
      .param(&Params::adapt_bin, "adapt_bin", "adapt: histogram bin width in Cr and Cb", 1, 64)
      .param(&Params::adapt_cb_min, "adapt_cb_min", "adapt: loose box, lowest Cb", 0, 255)
      .param(&Params::adapt_cb_max, "adapt_cb_max", "adapt: loose box, highest Cb", 0, 255)
      .param(&Params::adapt_cr_min, "adapt_cr_min", "adapt: loose box, lowest Cr (highest: cr_max)",
             0, 255)
      .param(&Params::adapt_ratio, "adapt_ratio",
             "adapt: the hand's share of a bin's normalised counts needed for skin", 0, 1)
      .param(&Params::open_px, "open_px", "opening kernel size (removes specks; 0 = none)", 0, 51)
      .param(&Params::close_px, "close_px", "closing kernel size (fills gaps; 0 = none)", 0, 51)
      .choice(&Params::route, "route",
              "fused (one-pass threshold, bit-packed morphology) or opencv (cvtColor, inRange, "
              "morphologyEx); the same mask",
              {"fused", "opencv"})
      .param(&Params::track_margin_px, "track_margin_px",
             "track: the window is the previous hand's bounding box grown by this much (-1 = "
             "no window: the whole image)",
             -1, 10000)
      .parallel()
      .example(
          "- id: skin_left\n  type: skin_mask\n  inputs: { image: rect_left.image }\n"
          "  params: { cb_min: 77, cb_max: 127, cr_min: 133, cr_max: 173 }")
      .build();
}

SkinMask::SkinMask(const Params& p) : p_(p) {
  if (p_.cb_min > p_.cb_max || p_.cr_min > p_.cr_max)
    throw ConfigError("skin_mask: cb_min/cr_min must not exceed cb_max/cr_max");
  if (p_.adapt_cb_min > p_.adapt_cb_max || p_.adapt_cr_min > p_.cr_max)
    throw ConfigError("skin_mask: adapt_cb_min/adapt_cr_min must not exceed adapt_cb_max/cr_max");
}

namespace {

// OpenCV's 8-bit BGR2YCrCb (fixed point, 14 bits): Y = (1868 B + 9617 G + 4899 R + 2^13) >> 14,
// Cr = sat(((R - Y) 11682 + 128 * 2^14 + 2^13) >> 14), Cb = sat(((B - Y) 9241 + ...) >> 14).
constexpr int kShift = 14, kRound = 1 << (kShift - 1), kDelta = 128 << kShift;
constexpr int kB2Y = 1868, kG2Y = 9617, kR2Y = 4899, kCrK = 11682, kCbK = 9241;

int chroma(int d, int k) {
  return std::clamp((d * k + kDelta + kRound) >> kShift, 0, 255);
}

// Cb (Cr) is monotonic in d = B - Y (R - Y), so lo <= Cb <= hi is lo_d <= d <= hi_d.
std::array<int16_t, 2> diff_range(int lo, int hi, int k) {
  int16_t dlo = 32767, dhi = -32768;  // empty when no difference maps into [lo, hi]
  for (int d = -255; d <= 255; ++d) {
    const int c = chroma(d, k);
    if (c < lo || c > hi) continue;
    dlo = std::min<int16_t>(dlo, static_cast<int16_t>(d));
    dhi = std::max<int16_t>(dhi, static_cast<int16_t>(d));
  }
  return {dlo, dhi};
}

}  // namespace

namespace {

// Eq. (1) on one row of n BGR pixels into d (0/255), the difference ranges from diff_range.
void threshold_row(const uint8_t* s, int n, std::array<int16_t, 2> bd, std::array<int16_t, 2> rd,
                   uint8_t* d) {
  const int16_t blo = bd[0], bhi = bd[1], rlo = rd[0], rhi = rd[1];
  int x = 0;
#if CV_SIMD128
  const cv::v_int16x8 vblo = cv::v_setall_s16(blo), vbhi = cv::v_setall_s16(bhi),
                      vrlo = cv::v_setall_s16(rlo), vrhi = cv::v_setall_s16(rhi);
  // Y by int16 pair dot products: (B, G) . (kB2Y, kG2Y) + (R, 2^13) . (kR2Y, 1).
  const cv::v_int16x8 k_bg(kB2Y, kG2Y, kB2Y, kG2Y, kB2Y, kG2Y, kB2Y, kG2Y);
  const cv::v_int16x8 k_r(kR2Y, 1, kR2Y, 1, kR2Y, 1, kR2Y, 1);
  const cv::v_int16x8 round = cv::v_setall_s16(kRound);
  for (; x + 16 <= n; x += 16) {
    cv::v_uint8x16 b8, g8, r8;
    cv::v_load_deinterleave(s + 3 * x, b8, g8, r8);
    cv::v_uint16x8 bu[2], gu[2], ru[2];
    cv::v_expand(b8, bu[0], bu[1]);
    cv::v_expand(g8, gu[0], gu[1]);
    cv::v_expand(r8, ru[0], ru[1]);
    cv::v_uint16x8 skin[2];
    for (int h = 0; h < 2; ++h) {
      const cv::v_int16x8 b = cv::v_reinterpret_as_s16(bu[h]), g = cv::v_reinterpret_as_s16(gu[h]),
                          r = cv::v_reinterpret_as_s16(ru[h]);
      cv::v_int16x8 bg0, bg1, rr0, rr1;
      cv::v_zip(b, g, bg0, bg1);
      cv::v_zip(r, round, rr0, rr1);
      const cv::v_int32x4 y0 = cv::v_dotprod(bg0, k_bg) + cv::v_dotprod(rr0, k_r);
      const cv::v_int32x4 y1 = cv::v_dotprod(bg1, k_bg) + cv::v_dotprod(rr1, k_r);
      const cv::v_int16x8 luma = cv::v_pack(y0 >> kShift, y1 >> kShift);
      const cv::v_int16x8 db = b - luma, dr = r - luma;
      skin[h] = cv::v_reinterpret_as_u16((db >= vblo) & (db <= vbhi) & (dr >= vrlo) & (dr <= vrhi));
    }
    // 0xFFFF lanes narrow (saturating) to 0xFF.
    cv::v_store(d + x, cv::v_pack(skin[0], skin[1]));
  }
#endif
  for (; x < n; ++x) {
    const int b = s[3 * x], g = s[3 * x + 1], r = s[3 * x + 2];
    const int luma = (b * kB2Y + g * kG2Y + r * kR2Y + kRound) >> kShift;
    const int db = b - luma, dr = r - luma;
    d[x] = db >= blo && db <= bhi && dr >= rlo && dr <= rhi ? 255 : 0;
  }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HF_SKIN_AVX2 1
// One channel of 16 BGR pixels (48 bytes in v0..v2) as 16-bit lanes, by the shuffles m0..m2.
__attribute__((target("avx2"))) inline __m256i gather_channel(__m128i v0, __m128i v1, __m128i v2,
                                                              __m128i m0, __m128i m1, __m128i m2) {
  return _mm256_cvtepu8_epi16(_mm_or_si128(
      _mm_or_si128(_mm_shuffle_epi8(v0, m0), _mm_shuffle_epi8(v1, m1)), _mm_shuffle_epi8(v2, m2)));
}

// threshold_row with AVX2 (checked at run time; the build targets the baseline): 16 pixels per
// step, deinterleaved by byte shuffles, and the arithmetic of threshold_row on all 16 at once in
// 256 bits. In-lane unpacking and packing keep the pixel order (lane 0: pixels 0-7, lane 1: 8-15).
__attribute__((target("avx2"))) void threshold_row_avx2(const uint8_t* s, int n,
                                                        std::array<int16_t, 2> bd,
                                                        std::array<int16_t, 2> rd, uint8_t* d) {
  const auto shuffle = [](int8_t a0, int8_t a1, int8_t a2, int8_t a3, int8_t a4, int8_t a5,
                          int8_t a6, int8_t a7, int8_t a8, int8_t a9, int8_t a10, int8_t a11,
                          int8_t a12, int8_t a13, int8_t a14, int8_t a15) {
    return _mm_setr_epi8(a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15);
  };
  constexpr int8_t z = -1;  // pshufb: zero
  // Channel c of pixel i sits at byte 3 i + c of the 48 loaded: in the first, second or third
  // 16 bytes.
  const __m128i b0 = shuffle(0, 3, 6, 9, 12, 15, z, z, z, z, z, z, z, z, z, z),
                b1 = shuffle(z, z, z, z, z, z, 2, 5, 8, 11, 14, z, z, z, z, z),
                b2 = shuffle(z, z, z, z, z, z, z, z, z, z, z, 1, 4, 7, 10, 13),
                g0 = shuffle(1, 4, 7, 10, 13, z, z, z, z, z, z, z, z, z, z, z),
                g1 = shuffle(z, z, z, z, z, 0, 3, 6, 9, 12, 15, z, z, z, z, z),
                g2 = shuffle(z, z, z, z, z, z, z, z, z, z, z, 2, 5, 8, 11, 14),
                r0 = shuffle(2, 5, 8, 11, 14, z, z, z, z, z, z, z, z, z, z, z),
                r1 = shuffle(z, z, z, z, z, 1, 4, 7, 10, 13, z, z, z, z, z, z),
                r2 = shuffle(z, z, z, z, z, z, z, z, z, z, 0, 3, 6, 9, 12, 15);
  const __m256i k_bg = _mm256_set1_epi32((kG2Y << 16) | kB2Y);
  const __m256i k_r = _mm256_set1_epi32((1 << 16) | kR2Y);
  const __m256i round = _mm256_set1_epi16(kRound);
  // lo <= v <= hi as lo - 1 < v < hi + 1 (the empty range's sentinels stay empty).
  const __m256i blo = _mm256_set1_epi16(static_cast<int16_t>(bd[0] - 1)),
                bhi = _mm256_set1_epi16(static_cast<int16_t>(bd[1] + 1)),
                rlo = _mm256_set1_epi16(static_cast<int16_t>(rd[0] - 1)),
                rhi = _mm256_set1_epi16(static_cast<int16_t>(rd[1] + 1));
  int x = 0;
  for (; x + 16 <= n; x += 16) {
    const uint8_t* q = s + 3 * x;
    const __m128i v0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
    const __m128i v1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 16));
    const __m128i v2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 32));
    const __m256i b = gather_channel(v0, v1, v2, b0, b1, b2),
                  g = gather_channel(v0, v1, v2, g0, g1, g2),
                  r = gather_channel(v0, v1, v2, r0, r1, r2);
    const __m256i y_lo = _mm256_add_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(b, g), k_bg),
                                          _mm256_madd_epi16(_mm256_unpacklo_epi16(r, round), k_r));
    const __m256i y_hi = _mm256_add_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(b, g), k_bg),
                                          _mm256_madd_epi16(_mm256_unpackhi_epi16(r, round), k_r));
    const __m256i luma =
        _mm256_packs_epi32(_mm256_srai_epi32(y_lo, kShift), _mm256_srai_epi32(y_hi, kShift));
    const __m256i db = _mm256_sub_epi16(b, luma), dr = _mm256_sub_epi16(r, luma);
    const __m256i skin = _mm256_and_si256(
        _mm256_and_si256(_mm256_cmpgt_epi16(db, blo), _mm256_cmpgt_epi16(bhi, db)),
        _mm256_and_si256(_mm256_cmpgt_epi16(dr, rlo), _mm256_cmpgt_epi16(rhi, dr)));
    // 0xFFFF lanes narrow (saturating) to 0xFF; lane 0 holds pixels 0-7, lane 1 pixels 8-15.
    const __m256i bytes = _mm256_permute4x64_epi64(_mm256_packs_epi16(skin, skin), 0x08);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(d + x), _mm256_castsi256_si128(bytes));
  }
  if (x < n) threshold_row(s + 3 * x, n - x, bd, rd, d + x);
}
// (cpu_init first: this runs among the static constructors.)
const bool kSkinAvx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
#endif

}  // namespace

cv::Mat skin_threshold_fused(const cv::Mat& bgr, const SkinMaskParams& p, bool wide) {
  CV_Assert(bgr.type() == CV_8UC3);
  const auto bd = diff_range(p.cb_min, p.cb_max, kCbK);
  const auto rd = diff_range(p.cr_min, p.cr_max, kCrK);
  cv::Mat mask(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
#ifdef HF_SKIN_AVX2
    if (wide && kSkinAvx2) {
      threshold_row_avx2(bgr.ptr<uint8_t>(y), bgr.cols, bd, rd, mask.ptr<uint8_t>(y));
      continue;
    }
#else
    (void)wide;
#endif
    threshold_row(bgr.ptr<uint8_t>(y), bgr.cols, bd, rd, mask.ptr<uint8_t>(y));
  }
  return mask;
}

namespace {

// A binary image as bit rows: row y is words [y * stride, (y + 1) * stride), one guard word on
// each side holding the border value, bit i of data word k = pixel 64 (k - 1) + i.
struct BitImage {
  int rows = 0, cols = 0, words = 0, stride = 0;
  std::vector<uint64_t> bits;
  BitImage(int r, int c, uint64_t fill)
      : rows(r), cols(c), words((c + 63) / 64), stride(words + 2), bits(size_t(r) * stride, fill) {}
  uint64_t* row(int y) { return bits.data() + size_t(y) * stride; }
  const uint64_t* row(int y) const { return bits.data() + size_t(y) * stride; }
};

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

// One erosion (Dilate = false) or dilation with `kernel` (8UC1, anchor at its centre, each row
// one run of ones or empty), OpenCV's semantics: dst(x, y) = min/max over the kernel's ones of
// src(x + i - ax, y + j - ay), pixels outside the image neutral (255 for erode, 0 for dilate).
// Horizontal pass: per distinct row run, the AND (OR) of the shifted source rows, each run built
// from the widest run it contains (the ellipse's runs are nested: one shift per column offset);
// vertical pass: the AND (OR) of the kernel rows' runs.
template <bool Dilate>
void morph_bits(const BitImage& src, BitImage& dst, const cv::Mat& kernel) {
  constexpr uint64_t kFill = Dilate ? 0 : ~uint64_t(0);
  const auto op = [](uint64_t a, uint64_t b) { return Dilate ? a | b : a & b; };
  const int ax = kernel.cols / 2, ay = kernel.rows / 2, nw = src.words;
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
  int dmin = 0, dmax = 0;
  for (const Span& sp : spans) dmin = std::min(dmin, sp.from), dmax = std::max(dmax, sp.to);
  const int nd = dmax - dmin + 1;
  std::vector<uint64_t> sh(static_cast<size_t>(nd) * nw);
  // Every word is written before it is read: no zero-filling.
  const std::unique_ptr<uint64_t[]> h(new uint64_t[spans.size() * size_t(src.rows) * nw]);
  const auto hrow = [&](int s, int y) { return h.get() + (size_t(s) * src.rows + y) * nw; };
  for (int y = 0; y < src.rows; ++y) {
    const uint64_t* in = src.row(y);
    // Pixel x + dx of the row for the 64 pixels of each data word (|dx| < 64; the guard words
    // hold the border), one branch-free loop per dx.
    for (int dx = dmin; dx <= dmax; ++dx) {
      uint64_t* __restrict o = sh.data() + size_t(dx - dmin) * nw;
      const uint64_t* __restrict c = in + 1;
      if (dx > 0) {
        for (int k = 0; k < nw; ++k) o[k] = (c[k] >> dx) | (c[k + 1] << (64 - dx));
      } else if (dx < 0) {
        for (int k = 0; k < nw; ++k) o[k] = (c[k] << -dx) | (c[k - 1] >> (64 + dx));
      } else {
        std::copy_n(c, nw, o);
      }
    }
    for (int s : order) {
      const Span& sp = spans[s];
      uint64_t* o = hrow(s, y);
      if (sp.base >= 0) {
        std::copy_n(hrow(sp.base, y), nw, o);
      } else {
        std::fill_n(o, nw, kFill);
      }
      for (int dx = sp.from; dx <= sp.to; ++dx) {  // the offsets not in the base yet
        if (sp.base >= 0 && dx >= spans[sp.base].from && dx <= spans[sp.base].to) continue;
        const uint64_t* v = sh.data() + size_t(dx - dmin) * nw;
        for (int k = 0; k < nw; ++k) o[k] = op(o[k], v[k]);
      }
    }
  }
  for (int y = 0; y < src.rows; ++y) {
    uint64_t* out = dst.row(y) + 1;
    std::fill_n(out, nw, kFill);
    for (const auto& [dy, s] : rows) {
      const int yy = y + dy;
      if (yy < 0 || yy >= src.rows) continue;  // outside the image: neutral
      const uint64_t* v = hrow(s, yy);
      for (int k = 0; k < nw; ++k) out[k] = op(out[k], v[k]);
    }
  }
}

}  // namespace

namespace {

// The opening and closing of binary_open_close on a packed image, in place (b: scratch).
void open_close_bits(BitImage& a, BitImage& b, int open_px, int close_px) {
  // Bits beyond the last column and guard words must hold the neutral value of the next
  // operation: all ones before an erosion, zeros before a dilation.
  const auto set_border = [](BitImage& im, bool ones) {
    const uint64_t fill = ones ? ~uint64_t(0) : 0;
    const int tail = im.cols - 64 * (im.words - 1);
    const uint64_t tail_mask = tail == 64 ? ~uint64_t(0) : (uint64_t(1) << tail) - 1;
    for (int y = 0; y < im.rows; ++y) {
      uint64_t* r = im.row(y);
      r[0] = r[im.words + 1] = fill;
      r[im.words] = (r[im.words] & tail_mask) | (fill & ~tail_mask);
    }
  };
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

}  // namespace

cv::Mat binary_open_close(const cv::Mat& mask, int open_px, int close_px) {
  CV_Assert(mask.type() == CV_8UC1);
  if (open_px <= 1 && close_px <= 1) return mask != 0;
  check_kernels(open_px, close_px);
  BitImage a(mask.rows, mask.cols, 0), b(mask.rows, mask.cols, 0);
  pack(mask, a);
  open_close_bits(a, b, open_px, close_px);
  cv::Mat out(mask.size(), CV_8UC1);
  unpack(a, out);
  return out;
}

cv::Mat skin_clean_up(const cv::Mat& mask, const SkinMaskParams& p) {
  CV_Assert(mask.type() == CV_8UC1);
  if (p.route == "fused") return binary_open_close(mask, p.open_px, p.close_px);
  cv::Mat out = mask != 0;
  if (p.open_px > 1)
    cv::morphologyEx(out, out, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.open_px, p.open_px}));
  if (p.close_px > 1)
    cv::morphologyEx(out, out, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.close_px, p.close_px}));
  return out;
}

cv::Mat skin_mask_ycbcr(const cv::Mat& bgr, const SkinMaskParams& p) {
  cv::Mat mask;
  if (p.route == "fused") {
    mask = skin_threshold_fused(bgr, p);
    if (p.open_px <= 1 && p.close_px <= 1) return mask;  // 0/255 already
  } else {
    cv::Mat ycrcb;
    cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);  // channel order Y, Cr, Cb
    cv::inRange(ycrcb, cv::Scalar(0, p.cr_min, p.cb_min), cv::Scalar(255, p.cr_max, p.cb_max),
                mask);
  }
  return skin_clean_up(mask, p);
}

void skin_adapt(const cv::Mat& ycrcb, const std::vector<cv::Point>& hand, const SkinMaskParams& p,
                cv::Mat& mask) {
  CV_Assert(ycrcb.type() == CV_8UC3 && mask.type() == CV_8UC1 && mask.size() == ycrcb.size());
  // The samples, on every second row and column (a histogram needs no more): inside the contour
  // eroded, outside it dilated, at half resolution (square kernels: separable, and the samples
  // need no round edges).
  const cv::Size half((ycrcb.cols + 1) / 2, (ycrcb.rows + 1) / 2);
  std::vector<cv::Point> small;  // the contour at half resolution, without repeated points
  small.reserve(hand.size());
  for (const cv::Point& q : hand)
    if (small.empty() || small.back() != cv::Point(q.x / 2, q.y / 2))
      small.emplace_back(q.x / 2, q.y / 2);
  cv::Mat fill = cv::Mat::zeros(half, CV_8UC1), inner, outer;
  cv::fillPoly(fill, std::vector<std::vector<cv::Point>>{small}, 255);
  const auto square = [](int r) {
    return cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1});
  };
  cv::erode(fill, inner, square((p.adapt_inner_px + 1) / 2));
  cv::dilate(fill, outer, square((p.adapt_outer_px + 1) / 2));
  // Bin of (Cr, Cb): row[Cr] + col[Cb] = Cr / w * bins + Cb / w.
  const int bins = 255 / p.adapt_bin + 1;
  std::array<int, 256> row{}, col{};
  for (int c = 0; c < 256; ++c) row[c] = c / p.adapt_bin * bins, col[c] = c / p.adapt_bin;
  // Two interleaved copies per histogram (even and odd samples): runs of one bin, the rule on a
  // hand, then do not wait on their own increments.
  const size_t nb = size_t(bins) * bins;
  std::vector<uint32_t> h(4 * nb, 0);  // [hand even, hand odd, background even, background odd]
  for (int y = 0; y < half.height; ++y) {
    const cv::Vec3b* v = ycrcb.ptr<cv::Vec3b>(2 * y);
    const uint8_t *in = inner.ptr<uint8_t>(y), *out = outer.ptr<uint8_t>(y);
    for (int x = 0; x < half.width; ++x) {
      const size_t k = size_t(row[v[2 * x][1]] + col[v[2 * x][2]]) + (x & 1) * nb;
      h[k] += in[x] & 1;
      h[2 * nb + k] += ~out[x] & 1;
    }
  }
  double hand_n = 0, back_n = 0;
  for (size_t k = 0; k < nb; ++k) {
    h[k] += h[nb + k], h[2 * nb + k] += h[3 * nb + k];
    hand_n += h[k], back_n += h[2 * nb + k];
  }
  if (hand_n < 25 || back_n < 25) return;
  // The decision per (Cr, Cb) (255 = skin): inside the loose box, the hand's normalised count of
  // the bin at least adapt_ratio of the two normalised counts' sum, and not zero.
  std::vector<uint8_t> skin(256 * 256, 0);
  for (int cr = p.adapt_cr_min; cr <= p.cr_max; ++cr)
    for (int cb = p.adapt_cb_min; cb <= p.adapt_cb_max; ++cb) {
      const size_t k = size_t(row[cr] + col[cb]);
      const double a = h[k] / hand_n, b = h[2 * nb + k] / back_n;
      skin[size_t(cr) << 8 | size_t(cb)] = h[k] > 0 && a >= p.adapt_ratio * (a + b) ? 255 : 0;
    }
  for (int y = 0; y < ycrcb.rows; ++y) {
    const uint8_t* v = ycrcb.ptr<uint8_t>(y);
    uint8_t* d = mask.ptr<uint8_t>(y);
    for (int x = 0; x < ycrcb.cols; ++x) d[x] |= skin[size_t(v[3 * x + 1]) << 8 | v[3 * x + 2]];
  }
}

void SkinMask::process(ProcessContext& ctx) {
  const cv::Mat& in = require_mat(ctx, "image");
  if (in.type() != CV_8UC3 && in.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected an 8UC3 BGR image or an 8UC1 mask, got " +
                       describe_mat(in));
  const HandContour* prev = ctx.get<HandContour>("track");
  const cv::Rect roi = track_window(prev, p_.track_margin_px, in.size());
  // An 8UC1 input is thresholded already (e.g. on the raw view): clean-up only. adapt needs the
  // previous hand, i.e. a window.
  const auto segment = [&](const cv::Mat& img) {
    if (img.type() != CV_8UC3) return skin_clean_up(img, p_);
    if (!p_.adapt || roi.empty()) return skin_mask_ycbcr(img, p_);
    // Eq. (1) (the fused threshold: faster than inRange on the conversion), the addition, then
    // the clean-up.
    cv::Mat m = skin_threshold_fused(img, p_), ycrcb;
    cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);  // channel order Y, Cr, Cb
    std::vector<cv::Point> hand(prev->points);
    for (cv::Point& q : hand) q -= roi.tl();
    skin_adapt(ycrcb, hand, p_, m);
    return skin_clean_up(m, p_);
  };
  if (roi.empty()) return ctx.emit("mask", segment(in));
  cv::Mat mask(in.size(), CV_8UC1);
  segment(in(roi)).copyTo(mask(roi));
  zero_outside(mask, roi);
  ctx.emit("mask", std::move(mask));
}

HF_REGISTER_NODE(SkinMask)

}  // namespace hf::nodes
