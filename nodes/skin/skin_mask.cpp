#include "nodes/skin/skin_mask.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec SkinMask::spec() {
  return SpecBuilder<SkinMask>("skin_mask", "skin")
      .summary("YCbCr skin threshold (eq. (1)) with morphological opening and closing.")
      .reference("Ng, Tan, Wong, Sec. III-B, eq. (1)")
      .input<cv::Mat>("image", "8UC3 BGR image")
      .output<cv::Mat>("mask", "8UC1 skin mask (255 = skin)")
      .param(&Params::cb_min, "cb_min", "lowest skin Cb", 0, 255)
      .param(&Params::cb_max, "cb_max", "highest skin Cb", 0, 255)
      .param(&Params::cr_min, "cr_min", "lowest skin Cr", 0, 255)
      .param(&Params::cr_max, "cr_max", "highest skin Cr", 0, 255)
      .param(&Params::open_px, "open_px", "opening kernel size (removes specks; 0 = none)", 0, 51)
      .param(&Params::close_px, "close_px", "closing kernel size (fills gaps; 0 = none)", 0, 51)
      .choice(&Params::route, "route",
              "fused (one-pass threshold, bit-packed morphology) or opencv (cvtColor, inRange, "
              "morphologyEx); the same mask",
              {"fused", "opencv"})
      .parallel()
      .example(
          "- id: skin_left\n  type: skin_mask\n  inputs: { image: rect_left.image }\n"
          "  params: { cb_min: 77, cb_max: 127, cr_min: 133, cr_max: 173 }")
      .build();
}

SkinMask::SkinMask(const Params& p) : p_(p) {
  if (p_.cb_min > p_.cb_max || p_.cr_min > p_.cr_max)
    throw ConfigError("skin_mask: cb_min/cr_min must not exceed cb_max/cr_max");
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

cv::Mat skin_threshold_fused(const cv::Mat& bgr, const SkinMaskParams& p) {
  CV_Assert(bgr.type() == CV_8UC3);
  const auto [blo, bhi] = diff_range(p.cb_min, p.cb_max, kCbK);
  const auto [rlo, rhi] = diff_range(p.cr_min, p.cr_max, kCrK);
  cv::Mat mask(bgr.size(), CV_8UC1);
  const int n = bgr.cols;
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* s = bgr.ptr<uint8_t>(y);
    uint8_t* d = mask.ptr<uint8_t>(y);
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
        const cv::v_int16x8 b = cv::v_reinterpret_as_s16(bu[h]),
                            g = cv::v_reinterpret_as_s16(gu[h]),
                            r = cv::v_reinterpret_as_s16(ru[h]);
        cv::v_int16x8 bg0, bg1, rr0, rr1;
        cv::v_zip(b, g, bg0, bg1);
        cv::v_zip(r, round, rr0, rr1);
        const cv::v_int32x4 y0 = cv::v_dotprod(bg0, k_bg) + cv::v_dotprod(rr0, k_r);
        const cv::v_int32x4 y1 = cv::v_dotprod(bg1, k_bg) + cv::v_dotprod(rr1, k_r);
        const cv::v_int16x8 luma = cv::v_pack(y0 >> kShift, y1 >> kShift);
        const cv::v_int16x8 db = b - luma, dr = r - luma;
        skin[h] =
            cv::v_reinterpret_as_u16((db >= vblo) & (db <= vbhi) & (dr >= vrlo) & (dr <= vrhi));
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

// Pixel x + dx of the padded row, for the 64 pixels of data word k (|dx| < 64).
inline uint64_t shifted(const uint64_t* r, int k, int dx) {
  if (dx == 0) return r[k];
  if (dx > 0) return (r[k] >> dx) | (r[k + 1] << (64 - dx));
  return (r[k] << -dx) | (r[k - 1] >> (64 + dx));
}

void pack(const cv::Mat& m, BitImage& b) {
  constexpr uint64_t kLow7 = 0x7F7F7F7F7F7F7F7FULL, kHigh = 0x8080808080808080ULL;
  for (int y = 0; y < m.rows; ++y) {
    const uint8_t* s = m.ptr<uint8_t>(y);
    uint64_t* r = b.row(y);
    for (int k = 0; k < b.words; ++k) {
      uint64_t w = 0;
      const int x0 = 64 * k, x1 = std::min(m.cols, x0 + 64);
      int x = x0;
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
    for (int dx = dmin; dx <= dmax; ++dx) {
      uint64_t* o = sh.data() + size_t(dx - dmin) * nw;
      for (int k = 0; k < nw; ++k) o[k] = shifted(in, k + 1, dx);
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

cv::Mat binary_open_close(const cv::Mat& mask, int open_px, int close_px) {
  CV_Assert(mask.type() == CV_8UC1);
  const bool open = open_px > 1, close = close_px > 1;
  if (!open && !close) return mask != 0;
  if (std::max(open_px, close_px) > 127)  // the shifts reach one word to either side
    throw ConfigError("skin_mask: open_px/close_px above 127");
  BitImage a(mask.rows, mask.cols, 0), b(mask.rows, mask.cols, 0);
  pack(mask, a);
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
  if (open) {
    step(open_px, false);
    step(open_px, true);
  }
  if (close) {
    step(close_px, true);
    step(close_px, false);
  }
  cv::Mat out(mask.size(), CV_8UC1);
  unpack(a, out);
  return out;
}

cv::Mat skin_mask_ycbcr(const cv::Mat& bgr, const SkinMaskParams& p) {
  if (p.route == "fused")
    return binary_open_close(skin_threshold_fused(bgr, p), p.open_px, p.close_px);
  cv::Mat ycrcb, mask;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);  // channel order Y, Cr, Cb
  cv::inRange(ycrcb, cv::Scalar(0, p.cr_min, p.cb_min), cv::Scalar(255, p.cr_max, p.cb_max), mask);
  if (p.open_px > 1)
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.open_px, p.open_px}));
  if (p.close_px > 1)
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {p.close_px, p.close_px}));
  return mask;
}

void SkinMask::process(ProcessContext& ctx) {
  ctx.emit("mask", skin_mask_ycbcr(require_mat(ctx, "image", CV_8UC3), p_));
}

HF_REGISTER_NODE(SkinMask)

}  // namespace hf::nodes
