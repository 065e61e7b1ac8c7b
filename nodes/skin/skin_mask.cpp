#include "nodes/skin/skin_mask.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>
#ifdef __x86_64__
#include <immintrin.h>
#endif

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/skin/bit_image.hpp"
#include "nodes/skin/skin_adapt.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/types/cpu.hpp"

namespace hf::nodes {

NodeSpec SkinMask::spec() {
  return SpecBuilder<SkinMask>("skin_mask", "skin")
      .summary("YCbCr skin threshold (eq. (1)) with morphological opening and closing.")
      .reference("Ng, Tan, Wong, Sec. III-B, eq. (1)")
      .input<cv::Mat>("image",
                      "8UC3 BGR image, or an 8UC1 mask thresholded already (clean-up only)",
                      {"8UC3", "8UC1"})
      .optional_input<HandContour>(
          "track", "the previous frame's hand (hand_contour.contour@prev): segment only around it")
      .output<cv::Mat>("mask", "8UC1 skin mask (255 = skin; 0 outside the track window)", {"8UC1"})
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
      .check(
          [](const Params& p) { return rules::not_above("cb_min", p.cb_min, "cb_max", p.cb_max); })
      .check(
          [](const Params& p) { return rules::not_above("cr_min", p.cr_min, "cr_max", p.cr_max); })
      .check([](const Params& p) {
        return rules::not_above("adapt_cb_min", p.adapt_cb_min, "adapt_cb_max", p.adapt_cb_max);
      })
      .check([](const Params& p) {
        return rules::not_above("adapt_cr_min", p.adapt_cr_min, "cr_max", p.cr_max);
      })
      .build();
}

SkinMask::SkinMask(const Params& p) : p_(p) {}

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

#ifdef HF_X86_AVX2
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
#ifdef HF_X86_AVX2
    if (wide && cpu_has_avx2()) {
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

// `m` as `out`: shared when `out` is empty, else copied into it (a window written in place).
void give(const cv::Mat& m, cv::Mat& out) {
  if (out.empty()) {
    out = m;
  } else {
    m.copyTo(out);
  }
}

}  // namespace

cv::Mat skin_clean_up(const cv::Mat& mask, const SkinMaskParams& p) {
  cv::Mat out;
  skin_clean_up(mask, p, out);
  return out;
}

void skin_clean_up(const cv::Mat& mask, const SkinMaskParams& p, cv::Mat& dst) {
  CV_Assert(mask.type() == CV_8UC1);
  if (p.route == "fused") return binary_open_close(mask, p.open_px, p.close_px, dst);
  cv::Mat out = mask != 0;
  if (p.open_px > 1)
    cv::morphologyEx(out, out, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.open_px, p.open_px}));
  if (p.close_px > 1)
    cv::morphologyEx(out, out, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.close_px, p.close_px}));
  give(out, dst);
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

void SkinMask::process(ProcessContext& ctx) {
  const cv::Mat& in = require_mat(ctx, "image");
  if (in.type() != CV_8UC3 && in.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected an 8UC3 BGR image or an 8UC1 mask, got " +
                       describe_mat(in));
  const HandContour* prev = ctx.get<HandContour>("track");
  const cv::Rect roi = track_window(prev, p_.track_margin_px, in.size());
  // An 8UC1 input is thresholded already (e.g. on the raw view): clean-up only. adapt needs the
  // previous hand, i.e. a window. The result goes into `out` (the window of the output mask).
  const auto segment = [&](const cv::Mat& img, cv::Mat& out) {
    if (img.type() != CV_8UC3) return skin_clean_up(img, p_, out);
    if (!p_.adapt || roi.empty()) return give(skin_mask_ycbcr(img, p_), out);
    // Eq. (1) and the window's chroma in one pass (the fused threshold), the addition, then the
    // clean-up.
    cv::Mat chroma;
    cv::Mat m = skin_threshold_chroma(img, p_, chroma);
    std::vector<cv::Point> hand(prev->points);
    for (cv::Point& q : hand) q -= roi.tl();
    skin_adapt(chroma, hand, p_, m);
    skin_clean_up(m, p_, out);
  };
  cv::Mat mask;
  if (roi.empty()) {
    segment(in, mask);
  } else {
    mask = buffers_.get(in.size(), CV_8UC1, roi);  // 0 outside the window
    cv::Mat window = mask(roi);
    segment(in(roi), window);
  }
  ctx.emit("mask", std::move(mask));
}

HF_REGISTER_NODE(SkinMask)

}  // namespace hf::nodes
