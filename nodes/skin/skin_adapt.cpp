#include "nodes/skin/skin_adapt.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>
#ifdef __x86_64__
#include <immintrin.h>
#endif

#include "nodes/skin/bit_image.hpp"
#include "nodes/types/cpu.hpp"

namespace hf::nodes {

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

#ifdef HF_X86_AVX2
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
#ifdef HF_X86_AVX2
  // The per-bin form for the AVX2 rows, when the box's bins number at most 256 and the division
  // by a multiplication is exact on 0..255 (adapt_bin >= 2).
  AdaptBits bits;
  bits.mul = (65536 + wb - 1) / wb, bits.rb_lo = cr_lo / wb, bits.bb_lo = cb_lo / wb;
  bits.nc = cb_hi / wb - bits.bb_lo + 1;
  const int bit_rows = cr_hi / wb - bits.rb_lo + 1;
  bool exact = wide && cpu_has_avx2() && wb >= 2 && bit_rows * bits.nc <= 256;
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

}  // namespace hf::nodes
