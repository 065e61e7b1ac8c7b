// The Kinect v1's raw 11-bit depth (disparity) <-> millimetres, shared by the freenect plugin's
// kinect_source (raw -> mm, when the depth comes as FREENECT_DEPTH_11BIT: fakenect dumps) and
// `handflow render-dataset rgbd ... --format fakenect` (mm -> raw, its exact inverse).
//
// The formula is Stéphane Magnenat's tangent fit of the Kinect's disparity (OpenKinect wiki,
// "Imaging Information"): depth_mm = 123.6 * tan(raw / 2842.5 + 1.1863). It is defined for raw
// 0 .. 1092 (305 mm .. the asymptote near raw 1093); raw 2047 is the device's "no reading", and
// anything beyond kMaxValidRaw reads as no reading (0 mm) too. One raw step is ~1.6 mm at
// 750 mm and ~45 mm at 4 m, so the round trip mm -> raw -> mm is within half a step.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace hf::kinect {

constexpr uint16_t kNoReadingRaw = 2047;
constexpr double kRawScale = 2842.5, kRawOffset = 1.1863, kDepthScaleMm = 123.6;
// The last raw value below 10 m (9.78 m; beyond it the tangent runs to its asymptote).
constexpr int kMaxValidRaw = 1057;

inline double raw_to_mm_exact(int raw) {
  return kDepthScaleMm * std::tan(raw / kRawScale + kRawOffset);
}

// raw -> mm as a 2048-entry table (0 = no reading), built once.
inline const std::array<uint16_t, 2048>& raw_to_mm_table() {
  static const std::array<uint16_t, 2048> table = [] {
    std::array<uint16_t, 2048> t{};
    for (int r = 0; r <= kMaxValidRaw; ++r)
      t[r] = static_cast<uint16_t>(std::lround(raw_to_mm_exact(r)));
    return t;
  }();
  return table;
}

inline uint16_t raw_to_mm(uint16_t raw) {
  return raw < 2048 ? raw_to_mm_table()[raw] : 0;
}

// mm -> the nearest raw value; 0 mm (no reading) and depths outside the formula's range
// (below raw 0's 305 mm, beyond kMaxValidRaw) become kNoReadingRaw.
inline uint16_t mm_to_raw(uint16_t mm) {
  if (mm == 0) return kNoReadingRaw;
  const double raw = (std::atan(mm / kDepthScaleMm) - kRawOffset) * kRawScale;
  const long r = std::lround(raw);
  if (r < 0 || r > kMaxValidRaw) return kNoReadingRaw;
  return static_cast<uint16_t>(r);
}

}  // namespace hf::kinect
