#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/depth/depth_png_source.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {
namespace {

// A hand-like disc at 700 mm with a hole of missing readings, a second object at the same depth
// but not connected, a part of the same blob beyond the depth band and the background at 1500.
cv::Mat scene() {
  cv::Mat d(200, 300, CV_16UC1, cv::Scalar(1500));
  cv::circle(d, cv::Point(100, 100), 30, cv::Scalar(700), cv::FILLED);
  cv::circle(d, cv::Point(100, 100), 4, cv::Scalar(0), cv::FILLED);          // the hole
  cv::circle(d, cv::Point(150, 100), 8, cv::Scalar(700), cv::FILLED);        // disconnected
  cv::rectangle(d, cv::Rect(95, 125, 10, 40), cv::Scalar(820), cv::FILLED);  // 12 cm behind
  cv::rectangle(d, cv::Rect(250, 90, 20, 20), cv::Scalar(700), cv::FILLED);  // outside 55 px
  return d;
}

TEST(LackDepthSegment, DiscDepthBandFloodFillAndHoleRepair) {
  NodeRunner r("type: lack_depth_segment\nparams: { radius_px: 55, depth_band_mm: 100 }");
  r.set("depth", scene());
  r.set("seed", HandSeed{{100, 110}, 700, true});
  r.step();
  const HandSegment& s = r.output("segment").get<HandSegment>();
  ASSERT_EQ(s.mask.type(), CV_8UC1);
  EXPECT_EQ(s.mask.size(), cv::Size(300, 200));
  EXPECT_EQ(s.mask.at<uint8_t>(100, 100), 255) << "the hole is filled";
  EXPECT_EQ(s.mask.at<uint8_t>(100, 150), 0) << "not connected to the seed";
  EXPECT_EQ(s.mask.at<uint8_t>(150, 100), 0) << "beyond 10 cm";
  EXPECT_EQ(s.mask.at<uint8_t>(100, 260), 0) << "beyond 55 px";
  const int area = cv::countNonZero(s.mask);
  EXPECT_NEAR(area, CV_PI * 30 * 30, 0.05 * CV_PI * 30 * 30);
  EXPECT_EQ(s.radius_px, 55);
  EXPECT_EQ(s.seed, cv::Point2f(100, 110));
  // the roi is the disc's box and bounds the hand
  EXPECT_EQ(s.roi, cv::Rect(45, 55, 111, 111));
  EXPECT_EQ(cv::countNonZero(s.mask(s.roi)), area);
  // Frames later, with the earlier masks released, a pooled mask holds only this frame's hand.
  const cv::Mat first = s.mask.clone();
  for (int i = 0; i < 3; ++i) {
    r.set("depth", scene());
    r.set("seed", HandSeed{{100, 110}, 700, true});
    r.step();
  }
  EXPECT_EQ(cv::countNonZero(r.output("segment").get<HandSegment>().mask != first), 0);
  r.set("depth", scene());
  r.set("seed", HandSeed{{100, 60}, 700, true});  // a disc higher up: a different box
  r.step();
  const HandSegment& moved = r.output("segment").get<HandSegment>();
  EXPECT_EQ(cv::countNonZero(moved.mask), cv::countNonZero(moved.mask(moved.roi)));
  EXPECT_EQ(first.at<uint8_t>(122, 85), 255);
  EXPECT_EQ(moved.mask.at<uint8_t>(122, 85), 0) << "beyond 55 px of the new seed";
}

TEST(LackDepthSegment, SeedOffTheHandUsesTheNearestHandPixel) {
  NodeRunner r("type: lack_depth_segment\nparams: { radius_px: 55, fill_holes: false }");
  r.set("depth", scene());
  r.set("seed", HandSeed{{100, 100}, 700, true});  // in the hole: a negative flood fill
  r.step();
  const HandSegment& s = r.output("segment").get<HandSegment>();
  EXPECT_EQ(s.mask.at<uint8_t>(80, 100), 255);
  EXPECT_EQ(s.mask.at<uint8_t>(100, 100), 0) << "no hole repair requested";
  EXPECT_EQ(s.mask.at<uint8_t>(10, 10), 0) << "not the background";
}

TEST(LackDepthSegment, EmptySeedWrongTypeAndNoHand) {
  NodeRunner r("type: lack_depth_segment");
  r.set("depth", scene());
  r.step();
  EXPECT_TRUE(r.output("segment").empty());
  r.set("depth", cv::Mat(200, 300, CV_16UC1, cv::Scalar(1500)));
  r.set("seed", HandSeed{{100, 100}, 700, true});
  r.step();
  EXPECT_TRUE(r.output("segment").empty()) << "nothing within the band";
  r.set("depth", cv::Mat(20, 20, CV_8UC3));
  r.set("seed", HandSeed{{10, 10}, 700, true});
  EXPECT_THROW(r.step(), std::exception);
}

class DepthPngSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("lack_png_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(DepthPngSourceTest, ReadsInNumericOrderAndConvertsUnits) {
  for (int n : {10, 2, 30}) {
    cv::Mat raw(4, 6, CV_16UC1, cv::Scalar(n * 80));  // n * 80 * 0.125 = n * 10 mm
    raw.at<uint16_t>(0, 0) = 0;
    cv::imwrite((dir_ / (std::to_string(n) + ".png")).string(), raw);
  }
  NodeRunner r("type: depth_png_source\nparams: { dir: " + dir_.string() +
               ", depth_unit_mm: 0.125 }");
  std::vector<int> got;
  while (r.step()) {
    const cv::Mat& d = r.output("depth").get<cv::Mat>();
    ASSERT_EQ(d.type(), CV_16UC1);
    EXPECT_EQ(d.at<uint16_t>(0, 0), 0);
    got.push_back(d.at<uint16_t>(1, 1));
    EXPECT_EQ(r.output("color").get<cv::Mat>().type(), CV_8UC3);
  }
  EXPECT_EQ(got, (std::vector<int>{20, 100, 300}));
}

// A missing folder fails at open; an 8-bit file is a corrupt input: left out and counted (the
// stream then ends, it being the only file), an error only under --strict.
TEST_F(DepthPngSourceTest, MissingFolderFailsAndEightBitFilesAreCorruptInputs) {
  NodeRunner missing("type: depth_png_source\nparams: { dir: " + (dir_ / "nope").string() + " }");
  EXPECT_THROW(missing.step(), std::exception);
  cv::imwrite((dir_ / "1.png").string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)));
  NodeRunner eight("type: depth_png_source\nparams: { dir: " + dir_.string() + " }");
  EXPECT_FALSE(eight.step());
  EXPECT_EQ(eight.corrupt_inputs().count(), 1u);
  ASSERT_EQ(eight.corrupt_inputs().examples().size(), 1u);
  EXPECT_NE(eight.corrupt_inputs().examples()[0].find("not a 16-bit depth PNG (4x4 CV_8UC1)"),
            std::string::npos)
      << eight.corrupt_inputs().examples()[0];
}

}  // namespace
}  // namespace hf::lack
