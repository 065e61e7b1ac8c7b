// hf::kinect raw 11-bit <-> mm (nodes/capture/kinect_raw_depth.hpp), against the formula itself.
#include "nodes/capture/kinect_raw_depth.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hf::kinect {

TEST(KinectRawDepth, TableIsTheTangentFormula) {
  for (int r : {0, 300, 600, 800, 1000, kMaxValidRaw})
    EXPECT_NEAR(raw_to_mm(r), 123.6 * std::tan(r / 2842.5 + 1.1863), 0.5) << r;
  EXPECT_EQ(raw_to_mm(0), 305);
  EXPECT_EQ(raw_to_mm(kNoReadingRaw), 0);
  EXPECT_EQ(raw_to_mm(kMaxValidRaw + 1), 0);  // beyond 10 m: the asymptote, no reading
  EXPECT_EQ(raw_to_mm(4095), 0);
}

TEST(KinectRawDepth, MmToRawIsTheInverseWithinHalfAStep) {
  for (int mm = 306; mm <= 9700; ++mm) {
    const uint16_t raw = mm_to_raw(static_cast<uint16_t>(mm));
    ASSERT_LE(raw, kMaxValidRaw) << mm;
    const double step = raw_to_mm_exact(raw + 1) - raw_to_mm_exact(raw);
    ASSERT_LE(std::abs(raw_to_mm(raw) - mm), step / 2 + 0.5) << mm;
  }
  EXPECT_EQ(mm_to_raw(0), kNoReadingRaw);
  EXPECT_EQ(mm_to_raw(250), kNoReadingRaw);    // nearer than raw 0
  EXPECT_EQ(mm_to_raw(20000), kNoReadingRaw);  // beyond kMaxValidRaw
  // ~1.6 mm a step at arm's length, where the Lack graph works.
  EXPECT_NEAR(raw_to_mm_exact(mm_to_raw(750) + 1) - raw_to_mm_exact(mm_to_raw(750)), 1.6, 0.2);
}

}  // namespace hf::kinect
