#include "nodes/stereo/stereo_rectify.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#ifdef __x86_64__
#include <immintrin.h>
#endif

#include <opencv2/calib3d.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/stereo/calibration_file.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/types/cpu.hpp"

namespace hf::nodes {

namespace {

// Bilinear weights of cv::remap's fixed-point maps (map2 = 32 ty + tx, fractions in 1/32 px) in
// 14 bits: (32 - tx)(32 - ty) 16 etc. sum to 2^14, and cv::remap's 15-bit table holds exactly
// twice these values (the products of multiples of 1/32 need no rounding), so rounding
// (sum + 2^13) >> 14 gives cv::remap's result bit for bit. Per fraction, 16 int16 in the order the
// vector code multiplies them: (top, bottom) pairs for the bytes B G R of pixel x, then of x + 1.
struct BilinearTable {
  alignas(16) int16_t w[1024][16];
  BilinearTable() {
    for (int f = 0; f < 1024; ++f) {
      const int tx = f & 31, ty = f >> 5;
      const int16_t w00 = static_cast<int16_t>((32 - tx) * (32 - ty) * 16),
                    w01 = static_cast<int16_t>(tx * (32 - ty) * 16),
                    w10 = static_cast<int16_t>((32 - tx) * ty * 16),
                    w11 = static_cast<int16_t>(tx * ty * 16);
      const int16_t t[16] = {w00, w10, w00, w10, w00, w10, w01, w11,
                             w01, w11, w01, w11, 0,   0,   0,   0};
      std::copy(t, t + 16, w[f]);
    }
  }
};
const BilinearTable& bilinear_table() {
  static const BilinearTable t;
  return t;
}

// One output pixel the general way: taps outside the image count as 0 (BORDER_CONSTANT).
[[maybe_unused]] void bilinear_pixel_border(const uint8_t* s, cv::Size size, int sx, int sy,
                                            int frac, uint8_t* d) {
  const int16_t* w = bilinear_table().w[frac];
  const int W[4] = {w[0], w[6], w[1], w[7]};  // w00, w01, w10, w11
  const size_t step = size_t(size.width) * 3;
  for (int c = 0; c < 3; ++c) {
    int acc = 0;
    for (int k = 0; k < 4; ++k) {
      const int x = sx + (k & 1), y = sy + (k >> 1);
      if (x >= 0 && y >= 0 && x < size.width && y < size.height)
        acc += W[k] * s[size_t(y) * step + size_t(x) * 3 + c];
    }
    d[c] = static_cast<uint8_t>((acc + (1 << 13)) >> 14);
  }
}

#ifdef HF_X86_AVX2
// One output pixel whose four taps are inside (the odd last pixels of a run below) (8 bytes
// readable at both tap rows). Writes its 3 bytes only: nothing past a run's end is touched.
inline void bilinear_pixel(const uint8_t* p, size_t step, int frac, uint8_t* d) {
  const int16_t* w = bilinear_table().w[frac];
#if CV_SIMD128
  cv::v_uint16x8 lo, hi;
  cv::v_zip(cv::v_expand_low(cv::v_load_low(p)), cv::v_expand_low(cv::v_load_low(p + step)), lo,
            hi);
  const cv::v_int32x4 a = cv::v_dotprod(cv::v_reinterpret_as_s16(lo), cv::v_load(w));
  const cv::v_int32x4 b = cv::v_dotprod(cv::v_reinterpret_as_s16(hi), cv::v_load(w + 8));
  const cv::v_int32x4 sum = (a + cv::v_extract<3>(a, b) + cv::v_setall_s32(1 << 13)) >> 14;
  const cv::v_uint16x8 s16 = cv::v_pack_u(sum, sum);
  const uint32_t px = cv::v_reinterpret_as_u32(cv::v_pack(s16, s16)).get0();
  std::memcpy(d, &px, 3);
#else
  const uint8_t* q = p + step;
  for (int c = 0; c < 3; ++c)
    d[c] = static_cast<uint8_t>(
        (p[c] * w[0] + p[c + 3] * w[6] + q[c] * w[1] + q[c + 3] * w[7] + (1 << 13)) >> 14);
#endif
}

// Four output pixels per step in 256 bits, for CPUs with AVX2 (checked at run time; the build
// itself targets the baseline). The same sum as bilinear_pixel, in two stages: (32 - ty) h(top) +
// ty h(bottom) with h(row) = (32 - tx) p(x) + tx p(x + 1) is exactly the sum of the four 14-bit
// weights divided by 16, so (v + 2^9) >> 10 is cv::remap's result bit for bit. Per pixel, one
// 128-bit lane holds both tap rows (8 bytes each): a byte shuffle pairs (x, x + 1) per channel and
// row, maddubs applies (32 - tx, tx) (u8 x s8, at most 8160: no saturation), madd applies
// (32 - ty, ty). `wt`: per pixel the bytes 32 - tx, tx, 32 - ty, ty. The source of the pixels
// kPrefetch ahead is prefetched: the input is usually not in the cache (a camera's new frame), and
// the taps' rows curve across pages, which the hardware prefetcher follows badly: 1.4-1.5x on
// preloaded frames, and the two stages another 1.4x (2026-12-20, a harness against cv::remap).
// `next`, `next_n`: the taps of the run that follows (a track window's next row), whose first
// pixels are prefetched during this run's last ones.
__attribute__((target("avx2"))) void bilinear_run_avx2(const uint8_t* s, size_t step,
                                                       const uint32_t* tap, const uint32_t* wt,
                                                       size_t n, uint8_t* d,
                                                       const uint32_t* next = nullptr,
                                                       size_t next_n = 0) {
  constexpr size_t kPrefetch = 64;
  constexpr int8_t z = -1;  // pshufb: zero
  const __m256i pairs = _mm256_broadcastsi128_si256(
      _mm_setr_epi8(0, 3, 8, 11, 1, 4, 9, 12, 2, 5, 10, 13, z, z, z, z));
  // The weights of pixels 0 and 1 (lanes 0 and 1) from the 16 weight bytes of four pixels; those
  // of pixels 2 and 3: 8 bytes further.
  const __m256i wx01 = _mm256_setr_epi8(0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 4, 5, 4, 5,
                                        4, 5, 4, 5, 4, 5, 4, 5, 4, 5, 4, 5);
  const __m256i wy01 = _mm256_setr_epi8(2, z, 3, z, 2, z, 3, z, 2, z, 3, z, 2, z, 3, z, 6, z, 7, z,
                                        6, z, 7, z, 6, z, 7, z, 6, z, 7, z);
  const __m256i wx23 = _mm256_add_epi8(wx01, _mm256_set1_epi8(8));
  const __m256i wy23 = _mm256_setr_epi8(10, z, 11, z, 10, z, 11, z, 10, z, 11, z, 10, z, 11, z, 14,
                                        z, 15, z, 14, z, 15, z, 14, z, 15, z, 14, z, 15, z);
  const __m256i round = _mm256_set1_epi32(1 << 9);
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 3, 6, 7);
  const __m128i compact = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, z, z, z, z);
  const auto taps = [&](size_t k) {  // pixel k's top row (8 bytes) and bottom row
    const uint8_t* p = s + (tap[k] >> 10);
    return _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)),
                              _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + step)));
  };
  // Four pixels from i on, the taps at `ahead` (if any) prefetched. The 16-byte store reaches 4
  // bytes past the 4 pixels, into two the next step writes.
  const auto four = [&](size_t i, const uint32_t* ahead) __attribute__((target("avx2"))) {
    if (ahead) {
      const char* q = reinterpret_cast<const char*>(s + (*ahead >> 10));
      _mm_prefetch(q, _MM_HINT_T0);
      _mm_prefetch(q + step, _MM_HINT_T0);
    }
    const __m256i w =
        _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(wt + i)));
    const __m256i a = _mm256_shuffle_epi8(
        _mm256_inserti128_si256(_mm256_castsi128_si256(taps(i)), taps(i + 1), 1), pairs);
    const __m256i b = _mm256_shuffle_epi8(
        _mm256_inserti128_si256(_mm256_castsi128_si256(taps(i + 2)), taps(i + 3), 1), pairs);
    const __m256i ha = _mm256_maddubs_epi16(a, _mm256_shuffle_epi8(w, wx01));
    const __m256i hb = _mm256_maddubs_epi16(b, _mm256_shuffle_epi8(w, wx23));
    const __m256i va = _mm256_srli_epi32(
        _mm256_add_epi32(_mm256_madd_epi16(ha, _mm256_shuffle_epi8(w, wy01)), round), 10);
    const __m256i vb = _mm256_srli_epi32(
        _mm256_add_epi32(_mm256_madd_epi16(hb, _mm256_shuffle_epi8(w, wy23)), round), 10);
    // Lane 0: pixels 0 and 2, lane 1: 1 and 3, one dword (B G R 0) each after packing.
    const __m256i p16 = _mm256_packs_epi32(va, vb);
    const __m256i p8 = _mm256_permutevar8x32_epi32(_mm256_packus_epi16(p16, p16), order);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(d + 3 * i),
                     _mm_shuffle_epi8(_mm256_castsi256_si128(p8), compact));
  };
  size_t i = 0;
  for (; i + 6 <= n && i + kPrefetch < n; i += 4) four(i, tap + i + kPrefetch);
  // The last kPrefetch pixels: the next run's first ones are prefetched (if any).
  for (; i + 6 <= n; i += 4) {
    const size_t k = i + kPrefetch - n;
    four(i, k < next_n ? next + k : nullptr);
  }
  d += 3 * i;
  for (; i < n; ++i, d += 3) bilinear_pixel(s + (tap[i] >> 10), step, tap[i] & 1023, d);
}
#endif

// cv::remap (linear, constant border) of the pixels of `roi`, the rest of `out` 0 (or, with
// keep_outside, as it is).
void remap_window(const cv::Mat& in, cv::Mat& out, const cv::Mat& map1, const cv::Mat& map2,
                  const cv::Rect& roi, bool keep_outside = false) {
  out.create(map1.size(), in.type());
  cv::Mat dst = out(roi);
  cv::remap(in, dst, map1(roi), map2(roi), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  if (!keep_outside && roi.size() != out.size()) zero_outside(out, roi);
}

// The row-major pixels [i0, i1) of `out` by the nearest source pixel (idx: its index per output
// pixel, -1 = outside the image: 0).
void nearest_span(const cv::Mat& src, const int32_t* idx, size_t i0, size_t i1, cv::Mat& out) {
  const uint8_t* s = src.ptr<uint8_t>();
  if (src.elemSize() == 1) {
    uint8_t* d = out.ptr<uint8_t>();
    for (size_t i = i0; i < i1; ++i) d[i] = idx[i] >= 0 ? s[idx[i]] : 0;
    return;
  }
  uint8_t* d = out.ptr<uint8_t>() + 3 * i0;
  for (size_t i = i0; i < i1; ++i, d += 3) {
    if (idx[i] < 0) {
      d[0] = d[1] = d[2] = 0;
      continue;
    }
    const uint8_t* q = s + 3 * size_t(idx[i]);
    d[0] = q[0], d[1] = q[1], d[2] = q[2];
  }
}

}  // namespace

NodeSpec StereoRectify::spec() {
  return SpecBuilder<StereoRectify>("stereo_rectify", "stereo")
      .summary("Undistorts and rectifies one view of a calibrated stereo pair (maps built once).")
      .reference("Ng, Tan, Wong, Sec. III-A (undistortion and rectification, Fig. 2)")
      .input<cv::Mat>("image", "8UC3 (or 8UC1) raw view of the calibrated size", {"8UC3", "8UC1"})
      .optional_input<HandContour>(
          "track",
          "the previous frame's hand (contour_<view>.contour@prev): rectify only around it")
      .output<cv::Mat>("image", "rectified view, the input's type (0 outside the track window)")
      .param(
          &Params::calibration, "calibration",
          "stereo calibration YAML; relative: first under the run's output folder, then as given")
      .choice(&Params::view, "view", "which camera this instance rectifies", {"left", "right"})
      .choice(&Params::interpolation, "interpolation",
              "linear (images) or nearest (masks: stays binary)", {"linear", "nearest"})
      .param(&Params::track_margin_px, "track_margin_px",
             "track: the window is the previous hand's bounding box grown by this much (-1 = "
             "no window: the whole image)",
             -1, 10000)
      .parallel()
      .example(
          "- id: rect_left\n  type: stereo_rectify\n  inputs: { image: camera.left }\n"
          "  params: { calibration: stereo_rig.yml, view: left }")
      .build();
}

void StereoRectify::open(const NodeEnv& env) {
  const synth::StereoRig rig = load_calibration(p_.calibration, env);
  const bool left = p_.view == "left";
  size_ = rig.size;
  if (p_.interpolation == "nearest") {
    // Fixed-point maps hold floor(x) in map1; nearest needs the rounded position.
    cv::Mat mx, my;
    cv::initUndistortRectifyMap(left ? rig.M1 : rig.M2, left ? rig.D1 : rig.D2,
                                left ? rig.R1 : rig.R2, left ? rig.P1 : rig.P2, size_, CV_32FC1, mx,
                                my);
    cv::convertMaps(mx, my, map1_, map2_, CV_16SC2, true);
    // The same rounded positions as source offsets (-1 = outside: the constant border, 0), so
    // process() is one gather per pixel instead of cv::remap's general nearest path.
    source_.resize(size_t(size_.area()));
    for (int y = 0; y < size_.height; ++y) {
      const cv::Vec2s* m = map1_.ptr<cv::Vec2s>(y);
      int32_t* o = source_.data() + size_t(y) * size_.width;
      for (int x = 0; x < size_.width; ++x) {
        const int sx = m[x][0], sy = m[x][1];
        o[x] = sx >= 0 && sy >= 0 && sx < size_.width && sy < size_.height ? sy * size_.width + sx
                                                                           : -1;
      }
    }
  } else {
    cv::initUndistortRectifyMap(left ? rig.M1 : rig.M2, left ? rig.D1 : rig.D2,
                                left ? rig.R1 : rig.R2, left ? rig.P1 : rig.P2, size_, CV_16SC2,
                                map1_, map2_);
    remap_.build(map1_, map2_);
  }
}

void BilinearRemap::build(const cv::Mat& map1, const cv::Mat& map2) {
  CV_Assert(map1.type() == CV_16SC2 && map2.type() == CV_16UC1 && map1.size() == map2.size());
  map1_ = map1;
  map2_ = map2;
  size_ = map1.size();
  const size_t n = size_t(size_.area()), step = size_t(size_.width) * 3;
  packed_ = step * size_.height < kGeneral;
  if (!packed_) return;
  tap_.resize(n);
  weight_.resize(n);
  for (int y = 0; y < size_.height; ++y) {
    const cv::Vec2s* m = map1.ptr<cv::Vec2s>(y);
    const uint16_t* f = map2.ptr<uint16_t>(y);
    for (int x = 0; x < size_.width; ++x) {
      const size_t i = size_t(y) * size_.width + x;
      const int sx = m[x][0], sy = m[x][1];
      const size_t o = size_t(std::max(sy, 0)) * step + size_t(std::max(sx, 0)) * 3;
      const bool inside = sx >= 0 && sy >= 0 && sx + 1 < size_.width && sy + 1 < size_.height &&
                          o + step + 8 <= step * size_.height && i + 2 < n;
      const uint32_t frac = f[x] & (cv::INTER_TAB_SIZE2 - 1), tx = frac & 31, ty = frac >> 5;
      tap_[i] = static_cast<uint32_t>(inside ? o : kGeneral) << 10 | frac;
      weight_[i] = (32 - tx) | tx << 8 | (32 - ty) << 16 | ty << 24;
    }
  }
  runs_.clear();
  for (size_t i = 0; i < n;) {
    if ((tap_[i] >> 10) == kGeneral) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < n && (tap_[j] >> 10) != kGeneral) ++j;
    runs_.emplace_back(i, j);
    i = j;
  }
}

void BilinearRemap::apply(const cv::Mat& in, cv::Mat& out, cv::Rect roi, bool keep_outside) const {
  CV_Assert(in.type() == CV_8UC3 && in.size() == size_);
  const cv::Rect all({0, 0}, size_);
  if (roi.empty()) roi = all;
  CV_Assert((roi & all) == roi);
#ifdef HF_X86_AVX2
  const bool fast = packed_ && cpu_has_avx2();
#else
  const bool fast = false;
#endif
  // Without AVX2 the per-pixel 128-bit code is no faster than cv::remap.
  if (!fast) return remap_window(in, out, map1_, map2_, roi, keep_outside);
  CV_Assert(!keep_outside || (out.size() == size_ && out.type() == CV_8UC3));
  out.create(size_, CV_8UC3);
  const cv::Mat src = in.isContinuous() ? in : in.clone();
  const uint8_t* s = src.ptr<uint8_t>();
  const size_t step = size_t(size_.width) * 3;
  uint8_t* d = out.ptr<uint8_t>();
  // Pixels [i, n) of the row-major image, or [i0, i1) of one row of the window: the inside runs
  // (found once, in build) by the vector code, the pixels between them the general way.
  const auto run = [&](size_t i, size_t n, size_t next = 0, size_t next_n = 0) {
    auto r =
        std::upper_bound(runs_.begin(), runs_.end(), i,
                         [](size_t v, const std::pair<size_t, size_t>& q) { return v < q.second; });
    while (i < n) {
      const size_t a = r == runs_.end() ? n : std::min(std::max(r->first, i), n);
      for (; i < a; ++i) {  // a tap outside
        const cv::Vec2s m = map1_.at<cv::Vec2s>(static_cast<int>(i / size_.width),
                                                static_cast<int>(i % size_.width));
        bilinear_pixel_border(s, size_, m[0], m[1], tap_[i] & 1023, d + 3 * i);
      }
      if (i >= n) break;
      const size_t b = std::min(r->second, n);
#ifdef HF_X86_AVX2
      // The prefetch runs on into the next window row when this run ends the row.
      const bool last = b == n && next_n > 0 && (tap_[next] >> 10) != kGeneral;
      bilinear_run_avx2(s, step, tap_.data() + i, weight_.data() + i, b - i, d + 3 * i,
                        last ? tap_.data() + next : nullptr, last ? next_n : 0);
#endif
      i = b;
      ++r;
    }
  };
  if (roi == all) return run(0, tap_.size());
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const size_t i0 = size_t(y) * size_.width + roi.x;
    const bool more = y + 1 < roi.y + roi.height;
    run(i0, i0 + roi.width, i0 + size_.width, more ? size_t(roi.width) : 0);
  }
  if (!keep_outside) zero_outside(out, roi);
}

void StereoRectify::process(ProcessContext& ctx) {
  const cv::Mat& in = require_mat(ctx, "image");
  if (in.type() != CV_8UC3 && in.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected an 8UC3 or 8UC1 image, got " + describe_mat(in));
  if (in.size() != size_)
    throw RuntimeError("input 'image': expected " + std::to_string(size_.width) + "x" +
                       std::to_string(size_.height) + " (the calibrated size), got " +
                       describe_mat(in));
  const cv::Rect all({0, 0}, size_);
  cv::Rect roi = track_window(ctx.get<HandContour>("track"), p_.track_margin_px, size_);
  if (roi.empty()) roi = all;
  cv::Mat out;
  if (p_.interpolation == "nearest") {
    const cv::Mat src = in.isContinuous() ? in : in.clone();
    const size_t w = size_t(size_.width);
    out.create(size_, in.type());
    for (int y = roi.y; y < roi.y + roi.height; ++y)
      nearest_span(src, source_.data(), y * w + roi.x, y * w + roi.x + roi.width, out);
    if (roi != all) zero_outside(out, roi);
  } else if (in.type() == CV_8UC3) {
    if (roi != all) out = buffers_.get(size_, CV_8UC3, roi);  // 0 outside the window
    remap_.apply(in, out, roi, roi != all);
  } else {
    remap_window(in, out, map1_, map2_, roi);
  }
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(StereoRectify)

}  // namespace hf::nodes
