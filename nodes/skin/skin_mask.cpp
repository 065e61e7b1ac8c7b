#include "nodes/skin/skin_mask.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstdlib>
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

// Eq. (1) on one row of n BGR pixels into d (0/255), the difference ranges from diff_range; with
// Chroma also each pixel's Cr << 8 | Cb (cvtColor's) into c.
template <bool Chroma>
void threshold_row(const uint8_t* s, int n, std::array<int16_t, 2> bd, std::array<int16_t, 2> rd,
                   uint8_t* d, uint16_t* c) {
  const int16_t blo = bd[0], bhi = bd[1], rlo = rd[0], rhi = rd[1];
  int x = 0;
#if CV_SIMD128
  const cv::v_int16x8 vblo = cv::v_setall_s16(blo), vbhi = cv::v_setall_s16(bhi),
                      vrlo = cv::v_setall_s16(rlo), vrhi = cv::v_setall_s16(rhi);
  // Y by int16 pair dot products: (B, G) . (kB2Y, kG2Y) + (R, 2^13) . (kR2Y, 1); Cr (Cb) the same
  // way: (R - Y, 2^13) . (kCrK, 1).
  const cv::v_int16x8 k_bg(kB2Y, kG2Y, kB2Y, kG2Y, kB2Y, kG2Y, kB2Y, kG2Y);
  const cv::v_int16x8 k_r(kR2Y, 1, kR2Y, 1, kR2Y, 1, kR2Y, 1);
  const cv::v_int16x8 k_cr(kCrK, 1, kCrK, 1, kCrK, 1, kCrK, 1);
  const cv::v_int16x8 k_cb(kCbK, 1, kCbK, 1, kCbK, 1, kCbK, 1);
  const cv::v_int16x8 round = cv::v_setall_s16(kRound), half = cv::v_setall_s16(128);
  // (d, 2^13) pairs . (k, 1), >> 14, + 128: cvtColor's chroma before its saturation.
  const auto chroma16 = [&](const cv::v_int16x8& diff, const cv::v_int16x8& k) {
    cv::v_int16x8 p0, p1;
    cv::v_zip(diff, round, p0, p1);
    return cv::v_pack(cv::v_dotprod(p0, k) >> kShift, cv::v_dotprod(p1, k) >> kShift) + half;
  };
  for (; x + 16 <= n; x += 16) {
    cv::v_uint8x16 b8, g8, r8;
    cv::v_load_deinterleave(s + 3 * x, b8, g8, r8);
    cv::v_uint16x8 bu[2], gu[2], ru[2];
    cv::v_expand(b8, bu[0], bu[1]);
    cv::v_expand(g8, gu[0], gu[1]);
    cv::v_expand(r8, ru[0], ru[1]);
    cv::v_uint16x8 skin[2];
    cv::v_int16x8 cr[2], cb[2];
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
      if constexpr (Chroma) cr[h] = chroma16(dr, k_cr), cb[h] = chroma16(db, k_cb);
    }
    // 0xFFFF lanes narrow (saturating) to 0xFF.
    cv::v_store(d + x, cv::v_pack(skin[0], skin[1]));
    if constexpr (Chroma) {
      // Saturated to bytes, then interleaved Cb, Cr: the little-endian words Cr << 8 | Cb.
      cv::v_uint8x16 lo, hi;
      cv::v_zip(cv::v_pack_u(cb[0], cb[1]), cv::v_pack_u(cr[0], cr[1]), lo, hi);
      cv::v_store(reinterpret_cast<uint8_t*>(c + x), lo);
      cv::v_store(reinterpret_cast<uint8_t*>(c + x + 8), hi);
    }
  }
#endif
  for (; x < n; ++x) {
    const int b = s[3 * x], g = s[3 * x + 1], r = s[3 * x + 2];
    const int luma = (b * kB2Y + g * kG2Y + r * kR2Y + kRound) >> kShift;
    const int db = b - luma, dr = r - luma;
    d[x] = db >= blo && db <= bhi && dr >= rlo && dr <= rhi ? 255 : 0;
    if constexpr (Chroma) c[x] = static_cast<uint16_t>(chroma(dr, kCrK) << 8 | chroma(db, kCbK));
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
// The chroma by pmulhrsw: (d 2k + 2^14) >> 15 = (d k + 2^13) >> 14 exactly (|d| <= 255, 2k <
// 2^15), i.e. cvtColor's rounding.
template <bool Chroma>
__attribute__((target("avx2"))) void threshold_row_avx2(const uint8_t* s, int n,
                                                        std::array<int16_t, 2> bd,
                                                        std::array<int16_t, 2> rd, uint8_t* d,
                                                        uint16_t* c) {
  if (n < 16) {  // narrower than one step
    threshold_row<Chroma>(s, n, bd, rd, d, c);
    return;
  }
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
  const __m256i k_cr = _mm256_set1_epi16(2 * kCrK), k_cb = _mm256_set1_epi16(2 * kCbK),
                half = _mm256_set1_epi16(128);
  // Per lane: bytes Cb 0-7, Cr 0-7 (after packus) to Cb 0, Cr 0, Cb 1, ... (words Cr << 8 | Cb).
  const __m256i interleave =
      _mm256_broadcastsi128_si256(shuffle(0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15));
  // lo <= v <= hi as lo - 1 < v < hi + 1 (the empty range's sentinels stay empty).
  const __m256i blo = _mm256_set1_epi16(static_cast<int16_t>(bd[0] - 1)),
                bhi = _mm256_set1_epi16(static_cast<int16_t>(bd[1] + 1)),
                rlo = _mm256_set1_epi16(static_cast<int16_t>(rd[0] - 1)),
                rhi = _mm256_set1_epi16(static_cast<int16_t>(rd[1] + 1));
  // The last step overlaps the one before when n is no multiple of 16 (the same values written
  // twice): one more step costs less than a call per row into the 128-bit code for the tail.
  for (int step = 0; step < n; step += 16) {
    const int x = std::min(step, n - 16);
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
    if constexpr (Chroma) {
      const __m256i cr = _mm256_add_epi16(_mm256_mulhrs_epi16(dr, k_cr), half),
                    cb = _mm256_add_epi16(_mm256_mulhrs_epi16(db, k_cb), half);
      const __m256i words = _mm256_shuffle_epi8(_mm256_packus_epi16(cb, cr), interleave);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(c + x), words);
    }
  }
}
// (cpu_init first: this runs among the static constructors.)
const bool kSkinAvx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
#endif

}  // namespace

namespace {

// skin_threshold_fused, and with Chroma the chroma plane of skin_threshold_chroma.
template <bool Chroma>
cv::Mat threshold_image(const cv::Mat& bgr, const SkinMaskParams& p, cv::Mat* chroma, bool wide) {
  CV_Assert(bgr.type() == CV_8UC3);
  const auto bd = diff_range(p.cb_min, p.cb_max, kCbK);
  const auto rd = diff_range(p.cr_min, p.cr_max, kCrK);
  cv::Mat mask(bgr.size(), CV_8UC1);
  if constexpr (Chroma) chroma->create(bgr.size(), CV_16UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* s = bgr.ptr<uint8_t>(y);
    uint8_t* d = mask.ptr<uint8_t>(y);
    uint16_t* c = Chroma ? chroma->ptr<uint16_t>(y) : nullptr;
#ifdef HF_SKIN_AVX2
    if (wide && kSkinAvx2) {
      threshold_row_avx2<Chroma>(s, bgr.cols, bd, rd, d, c);
      continue;
    }
#else
    (void)wide;
#endif
    threshold_row<Chroma>(s, bgr.cols, bd, rd, d, c);
  }
  return mask;
}

}  // namespace

cv::Mat skin_threshold_fused(const cv::Mat& bgr, const SkinMaskParams& p, bool wide) {
  return threshold_image<false>(bgr, p, nullptr, wide);
}

cv::Mat skin_threshold_chroma(const cv::Mat& bgr, const SkinMaskParams& p, cv::Mat& chroma,
                              bool wide) {
  return threshold_image<true>(bgr, p, &chroma, wide);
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

namespace {

// adapt's decision as a look-up: table[(Cr - cr_lo) * w + Cb - cb_lo] (0 or 255) for Cr in
// [cr_lo, cr_hi] and Cb in [cb_lo, cb_hi] (the skin colours' bounding box), 0 elsewhere.
struct AdaptTable {
  const uint8_t* table;
  int w, cr_lo, cr_hi, cb_lo, cb_hi;
};

// adapt's decision on one row of n pixels (chroma c, mask d): a pixel eq. (1) rejected (d = 0)
// takes the table's value; d = 255 stays (d |= the decision). Only pixels in the box are looked up.
void add_adapted_row(const uint16_t* c, int n, const AdaptTable& t, uint8_t* d) {
  const int crs = t.cr_hi - t.cr_lo, cbs = t.cb_hi - t.cb_lo;
  const auto look_up = [&](int x) {
    const int cr = (c[x] >> 8) - t.cr_lo, cb = (c[x] & 255) - t.cb_lo;
    if (unsigned(cr) <= unsigned(crs) && unsigned(cb) <= unsigned(cbs))
      d[x] = t.table[cr * t.w + cb];
  };
  int x = 0;
#if CV_SIMD128
  // The box as unsigned ranges (wrapping subtraction): Cr on the whole word, Cb on its low byte.
  const cv::v_uint16x8 cr_min = cv::v_setall_u16(static_cast<uint16_t>(t.cr_lo << 8)),
                       cr_span = cv::v_setall_u16(static_cast<uint16_t>(crs << 8 | 255)),
                       cb_min = cv::v_setall_u16(static_cast<uint16_t>(t.cb_lo)),
                       cb_span = cv::v_setall_u16(static_cast<uint16_t>(cbs)),
                       low = cv::v_setall_u16(255);
  const cv::v_uint8x16 zero = cv::v_setzero_u8();
  const auto in_box = [&](const cv::v_uint16x8& v) {
    return (cv::v_sub_wrap(v, cr_min) <= cr_span) & (cv::v_sub_wrap(v & low, cb_min) <= cb_span);
  };
  for (; x + 16 <= n; x += 16) {
    const cv::v_uint8x16 look =
        cv::v_pack(in_box(cv::v_load(c + x)), in_box(cv::v_load(c + x + 8))) &
        (cv::v_load(d + x) == zero);
    for (unsigned bits = cv::v_signmask(look); bits; bits &= bits - 1)
      look_up(x + std::countr_zero(bits));
  }
#endif
  for (; x < n; ++x)
    if (!d[x]) look_up(x);
}

// The same decision per bin, for add_adapted_avx2: within the box, a colour is skin when bit
// k = (Cr / bin - rb_lo) * nc + Cb / bin - bb_lo of `bits` is set (at most 256 bins), the
// division as (v * mul) >> 16.
struct AdaptBits {
  std::array<uint8_t, 32> bits{};
  int mul = 0, rb_lo = 0, bb_lo = 0, nc = 0;
};

#ifdef HF_SKIN_AVX2
// add_adapted_row on every row of `chroma` with AVX2, 32 pixels per step: the bin index k of each
// pixel in 16-bit lanes, narrowed to bytes; bit k by byte shuffles (byte k >> 3 of the 32 from two
// 16-byte tables, then the bit k & 7), and only inside the box. d |= the decision for every pixel
// (d = 255 stays).
__attribute__((target("avx2"))) void add_adapted_avx2(const cv::Mat& chroma, const AdaptTable& t,
                                                      const AdaptBits& b, cv::Mat& mask) {
  const __m256i low = _mm256_set1_epi16(255), ones = _mm256_set1_epi16(-1);
  const __m256i cr_lo = _mm256_set1_epi16(static_cast<int16_t>(t.cr_lo)),
                cr_past = _mm256_set1_epi16(static_cast<int16_t>(t.cr_hi - t.cr_lo + 1)),
                cb_lo = _mm256_set1_epi16(static_cast<int16_t>(t.cb_lo)),
                cb_past = _mm256_set1_epi16(static_cast<int16_t>(t.cb_hi - t.cb_lo + 1));
  const __m256i mul = _mm256_set1_epi16(static_cast<int16_t>(b.mul)),
                rb_lo = _mm256_set1_epi16(static_cast<int16_t>(b.rb_lo)),
                bb_lo = _mm256_set1_epi16(static_cast<int16_t>(b.bb_lo)),
                nc = _mm256_set1_epi16(static_cast<int16_t>(b.nc));
  const __m256i bits_lo = _mm256_broadcastsi128_si256(
                    _mm_loadu_si128(reinterpret_cast<const __m128i*>(b.bits.data()))),
                bits_hi = _mm256_broadcastsi128_si256(
                    _mm_loadu_si128(reinterpret_cast<const __m128i*>(b.bits.data() + 16)));
  const __m256i bit_of =
      _mm256_setr_epi8(1, 2, 4, 8, 16, 32, 64, -128, 1, 2, 4, 8, 16, 32, 64, -128, 1, 2, 4, 8, 16,
                       32, 64, -128, 1, 2, 4, 8, 16, 32, 64, -128);
  const __m256i seven = _mm256_set1_epi8(7), byte_mask = _mm256_set1_epi8(31);
  const int n = chroma.cols;
  for (int y = 0; y < chroma.rows; ++y) {
    const uint16_t* c = chroma.ptr<uint16_t>(y);
    uint8_t* d = mask.ptr<uint8_t>(y);
    if (n < 32) {
      add_adapted_row(c, n, t, d);
      continue;
    }
    // The last step overlaps the one before when n is no multiple of 32 (d |= a function of the
    // chroma gives the same twice): one more step costs less than a call per row into the 128-bit
    // code for the tail (measured: more than the row's own steps).
    for (int step = 0; step < n; step += 32) {
      const int x = std::min(step, n - 32);
      __m256i* out = reinterpret_cast<__m256i*>(d + x);
      const __m256i m = _mm256_loadu_si256(out);
      if (_mm256_testc_si256(m, ones)) continue;  // skin by eq. (1) already
      __m256i k[2], in[2];
      for (int h = 0; h < 2; ++h) {
        const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + x + 16 * h));
        const __m256i cr = _mm256_srli_epi16(v, 8), cb = _mm256_and_si256(v, low);
        const __m256i r = _mm256_sub_epi16(cr, cr_lo), q = _mm256_sub_epi16(cb, cb_lo);
        in[h] = _mm256_and_si256(
            _mm256_and_si256(_mm256_cmpgt_epi16(r, ones), _mm256_cmpgt_epi16(cr_past, r)),
            _mm256_and_si256(_mm256_cmpgt_epi16(q, ones), _mm256_cmpgt_epi16(cb_past, q)));
        // In the box k is 0..255; elsewhere anything (masked by `in`).
        k[h] = _mm256_add_epi16(
            _mm256_mullo_epi16(_mm256_sub_epi16(_mm256_mulhi_epu16(cr, mul), rb_lo), nc),
            _mm256_sub_epi16(_mm256_mulhi_epu16(cb, mul), bb_lo));
        k[h] = _mm256_and_si256(k[h], low);
      }
      // In-lane packing interleaves the halves' quarters: 0xD8 restores the pixel order.
      const __m256i kb = _mm256_permute4x64_epi64(_mm256_packus_epi16(k[0], k[1]), 0xD8);
      const __m256i inb = _mm256_permute4x64_epi64(_mm256_packs_epi16(in[0], in[1]), 0xD8);
      const __m256i byte = _mm256_and_si256(_mm256_srli_epi16(kb, 3), byte_mask);
      // Byte k >> 3: bits 0-3 index a 16-byte table, bit 4 (moved to bit 7) picks which.
      const __m256i word =
          _mm256_blendv_epi8(_mm256_shuffle_epi8(bits_lo, byte), _mm256_shuffle_epi8(bits_hi, byte),
                             _mm256_slli_epi16(byte, 3));
      const __m256i bit = _mm256_shuffle_epi8(bit_of, _mm256_and_si256(kb, seven));
      const __m256i skin =
          _mm256_and_si256(_mm256_cmpeq_epi8(_mm256_and_si256(word, bit), bit), inb);
      _mm256_storeu_si256(out, _mm256_or_si256(m, skin));
    }
  }
}
#endif

// One erosion (Dilate = false) or dilation of `src` by a (2 r + 1)-square (r < 64) into `dst`:
// per row the AND (OR) of the row shifted by -r..r (guard words and bits past the last column
// neutral: set_border), then of the 2 r + 1 rows' results (rows outside the image neutral), i.e.
// cv::erode/dilate's result with the default border. (morph_bits does any kernel but costs
// several loops per row, which on adapt's narrow images weigh more than the words.)
template <bool Dilate>
void square_bits(const BitImage& src, BitImage& dst, int r) {
  constexpr uint64_t kFill = Dilate ? 0 : ~uint64_t(0);
  const auto op = [](uint64_t a, uint64_t b) { return Dilate ? a | b : a & b; };
  const int nw = src.words;
  std::vector<uint64_t> h(size_t(src.rows) * nw);
  for (int y = 0; y < src.rows; ++y) {
    const uint64_t* c = src.row(y) + 1;
    uint64_t* o = h.data() + size_t(y) * nw;
    for (int k = 0; k < nw; ++k) {
      uint64_t a = c[k];
      for (int d = 1; d <= r; ++d)  // pixels x + d and x - d
        a = op(op(a, (c[k] >> d) | (c[k + 1] << (64 - d))), (c[k] << d) | (c[k - 1] >> (64 - d)));
      o[k] = a;
    }
  }
  for (int y = 0; y < src.rows; ++y) {
    uint64_t* out = dst.row(y) + 1;
    const int y0 = std::max(0, y - r), y1 = std::min(src.rows - 1, y + r);
    for (int k = 0; k < nw; ++k) {
      uint64_t a = kFill;
      for (int j = y0; j <= y1; ++j) a = op(a, h[size_t(j) * nw + k]);
      out[k] = a;
    }
  }
}

// Sets pixels x0..x1 of row y.
void set_run(BitImage& b, int y, int x0, int x1) {
  uint64_t* r = b.row(y) + 1;
  for (int k = x0 >> 6; k <= x1 >> 6; ++k) {
    const int lo = std::max(x0 - 64 * k, 0), hi = std::min(x1 - 64 * k, 63);
    r[k] |= (~uint64_t(0) >> (63 - hi)) & (~uint64_t(0) << lo);
  }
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

// adapt's samples of a window of `size`, at half resolution (every second row and column: a
// histogram needs no more): the hand (inner: the contour filled, eroded) and what lies within the
// background's distance (outer: the fill dilated; the background sample is outside it), as bits.
// Square kernels: the samples need no round edges.
struct AdaptSamples {
  BitImage inner, outer;
};

AdaptSamples adapt_samples(cv::Size size, const std::vector<cv::Point>& hand,
                           const SkinMaskParams& p) {
  const cv::Size half((size.width + 1) / 2, (size.height + 1) / 2);
  std::vector<cv::Point> small;  // the contour at half resolution, without repeated points
  small.reserve(hand.size());
  for (const cv::Point& q : hand)
    if (small.empty() || small.back() != cv::Point(q.x / 2, q.y / 2))
      small.emplace_back(q.x / 2, q.y / 2);
  // The fill, by fill_unit_polygon where it applies (a contour's chain in the window: unit steps,
  // also at half resolution), else by fillPoly.
  BitImage bits(half.height, half.width, 0);
  if (!fill_unit_polygon(small, bits)) {
    cv::Mat fill = cv::Mat::zeros(half, CV_8UC1);
    cv::fillPoly(fill, std::vector<std::vector<cv::Point>>{small}, 255);
    pack(fill, bits);
  }
  // Erosion and dilation on the bits (OpenCV's results, default border).
  const auto radius = [](int px) {
    const int r = (px + 1) / 2;
    CV_Assert(r < 64);  // the shifts reach one word to either side
    return r;
  };
  AdaptSamples s{BitImage(half.height, half.width, 0), BitImage(half.height, half.width, 0)};
  set_border(bits, true);
  square_bits<false>(bits, s.inner, radius(p.adapt_inner_px));
  set_border(bits, false);
  square_bits<true>(bits, s.outer, radius(p.adapt_outer_px));
  return s;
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

}  // namespace

void skin_adapt_samples(cv::Size window, const std::vector<cv::Point>& hand,
                        const SkinMaskParams& p, cv::Mat& inner, cv::Mat& outer) {
  const AdaptSamples s = adapt_samples(window, hand, p);
  inner.create(s.inner.rows, s.inner.cols, CV_8UC1);
  outer.create(s.outer.rows, s.outer.cols, CV_8UC1);
  unpack(s.inner, inner);
  unpack(s.outer, outer);
}

void skin_adapt(const cv::Mat& chroma, const std::vector<cv::Point>& hand, const SkinMaskParams& p,
                cv::Mat& mask, bool wide) {
  CV_Assert(chroma.type() == CV_16UC1 && mask.type() == CV_8UC1 && mask.size() == chroma.size());
  const int cr0 = p.adapt_cr_min, cb0 = p.adapt_cb_min, w = p.adapt_cb_max - cb0 + 1;
  if (cr0 > p.cr_max || w <= 0) return;  // an empty loose box
  const AdaptSamples samples = adapt_samples(chroma.size(), hand, p);
  const int half_w = samples.inner.cols, half_h = samples.inner.rows;
  const double hand_n = count_bits(samples.inner),
               back_n = double(half_w) * half_h - count_bits(samples.outer);
  if (hand_n < 25 || back_n < 25) return;
  // Only the bins (adapt_bin wide in Cr and Cb) that meet the loose box are counted (the decision
  // reads no others): bin (Cr / adapt_bin - rb0, Cb / adapt_bin - bb0) at row[Cr] + col[Cb] <
  // nb; a colour in none has row[Cr] or col[Cb] = nb.
  const int wb = p.adapt_bin, rb0 = cr0 / wb, bb0 = cb0 / wb;
  const int nr = p.cr_max / wb - rb0 + 1, nc = p.adapt_cb_max / wb - bb0 + 1, nb = nr * nc;
  std::array<int, 256> row, col;
  for (int c = 0; c < 256; ++c) {
    const int r = c / wb - rb0, b = c / wb - bb0;
    row[c] = r >= 0 && r < nr ? r * nc : nb;
    col[c] = b >= 0 && b < nc ? b : nb;
  }
  // One increment per sample, at its class's offset (hand [0, nb), background [3 nb, 4 nb); the
  // ring between the two samples and colours in no bin land in the rest), in two copies (even
  // and odd samples): runs of one bin, the rule on a hand, then do not wait on their own
  // increments. The class by inner | outer << 1: 0 background, 2 ring, 3 hand (1 cannot be:
  // inner lies in outer).
  const size_t copy = size_t(9) * nb;
  const std::array<size_t, 4> offset{size_t(3) * nb, 0, size_t(6) * nb, 0};
  std::vector<uint32_t> h(2 * copy, 0);
  for (int y = 0; y < half_h; ++y) {
    const uint16_t* v = chroma.ptr<uint16_t>(2 * y);
    const uint64_t *in = samples.inner.row(y) + 1, *out = samples.outer.row(y) + 1;
    for (int k = 0; k < samples.inner.words; ++k) {
      uint64_t i = in[k], o = out[k];  // the samples' classes, two per step
      const int x1 = std::min(half_w, 64 * k + 64);
      for (int x = 64 * k; x < x1; x += 2, i >>= 2, o >>= 2) {
        const unsigned c = v[2 * x];
        ++h[offset[(i & 1) | (o & 1) << 1] + row[c >> 8] + col[c & 255]];
        if (x + 1 == x1) break;
        const unsigned d = v[2 * x + 2];
        ++h[copy + offset[(i >> 1 & 1) | (o & 2)] + row[d >> 8] + col[d & 255]];
      }
    }
  }
  // The decision per bin (skin: the hand's normalised count at least adapt_ratio of the two
  // normalised counts' sum, and not zero), then per (Cr, Cb) of the loose box (255 = skin), with
  // the bounding box of the skin colours, to which the look-ups are restricted.
  std::vector<uint8_t> bin_skin(nb);
  for (int k = 0; k < nb; ++k) {
    const uint32_t hand_k = h[k] + h[copy + k], back_k = h[3 * nb + k] + h[copy + 3 * nb + k];
    const double a = hand_k / hand_n, b = back_k / back_n;
    bin_skin[k] = hand_k > 0 && a >= p.adapt_ratio * (a + b);
  }
  std::vector<uint8_t> skin(size_t(p.cr_max - cr0 + 1) * w, 0);
  int cr_lo = 256, cr_hi = -1, cb_lo = 256, cb_hi = -1;
  for (int cr = cr0; cr <= p.cr_max; ++cr)
    for (int cb = cb0; cb <= p.adapt_cb_max; ++cb) {
      if (!bin_skin[row[cr] + col[cb]]) continue;
      skin[size_t(cr - cr0) * w + (cb - cb0)] = 255;
      cr_lo = std::min(cr_lo, cr), cr_hi = std::max(cr_hi, cr);
      cb_lo = std::min(cb_lo, cb), cb_hi = std::max(cb_hi, cb);
    }
  if (cr_hi < 0) return;  // no colour to add
  const AdaptTable t{
      skin.data() + size_t(cr_lo - cr0) * w + (cb_lo - cb0), w, cr_lo, cr_hi, cb_lo, cb_hi};
#ifdef HF_SKIN_AVX2
  // The per-bin form for the AVX2 rows, when the box's bins number at most 256 and the division
  // by a multiplication is exact on 0..255 (adapt_bin >= 2).
  AdaptBits bits;
  bits.mul = (65536 + wb - 1) / wb, bits.rb_lo = cr_lo / wb, bits.bb_lo = cb_lo / wb;
  bits.nc = cb_hi / wb - bits.bb_lo + 1;
  const int bit_rows = cr_hi / wb - bits.rb_lo + 1;
  bool exact = wide && kSkinAvx2 && wb >= 2 && bit_rows * bits.nc <= 256;
  for (int v = 0; exact && v < 256; ++v) exact = (v * bits.mul) >> 16 == v / wb;
  if (exact) {
    for (int r = 0; r < bit_rows; ++r)
      for (int q = 0; q < bits.nc; ++q) {
        const int i = r * bits.nc + q;
        // The bin's decision: any of its colours in the loose box has it.
        const int cr = std::max((bits.rb_lo + r) * wb, cr0),
                  cb = std::max((bits.bb_lo + q) * wb, cb0);
        if (bin_skin[row[cr] + col[cb]]) bits.bits[i >> 3] |= uint8_t(1 << (i & 7));
      }
    add_adapted_avx2(chroma, t, bits, mask);
    return;
  }
#else
  (void)wide;
#endif
  for (int y = 0; y < chroma.rows; ++y)
    add_adapted_row(chroma.ptr<uint16_t>(y), chroma.cols, t, mask.ptr<uint8_t>(y));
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
    // Eq. (1) and the window's chroma in one pass (the fused threshold), the addition, then the
    // clean-up.
    cv::Mat chroma;
    cv::Mat m = skin_threshold_chroma(img, p_, chroma);
    std::vector<cv::Point> hand(prev->points);
    for (cv::Point& q : hand) q -= roi.tl();
    skin_adapt(chroma, hand, p_, m);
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
