// box_skin_mask and skin_hand_boxes on constructed images: a hand of several skin tones under
// coloured light on a textured background, segmented inside its box against the drawn shape
// (IoU), where eq. (1)'s fixed box fails; and hand_box_files' file format.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/io/hand_box_files.hpp"
#include "nodes/skin/box_skin_mask.hpp"
#include "nodes/skin/skin_hand_boxes.hpp"
#include "nodes/skin/skin_mask.hpp"
#include "nodes/types/hand_types.hpp"

namespace {

// A hand: palm ellipse and four finger bars and a thumb, 255 inside.
cv::Mat hand_shape(cv::Size size, cv::Point palm) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  cv::ellipse(m, palm, {45, 55}, 0, 0, 360, 255, cv::FILLED);
  for (int k = 0; k < 4; ++k)
    cv::rectangle(m, cv::Rect(palm.x - 40 + 22 * k, palm.y - 120, 15, 80), 255, cv::FILLED);
  cv::line(m, palm + cv::Point(40, 10), palm + cv::Point(95, -30), 255, 16);
  return m;
}

struct Tone {
  const char* name;
  cv::Vec3d bgr;  // reflectance under white light
};
struct Light {
  const char* name;
  cv::Vec3d gain;  // per channel B, G, R
};

// Skin of `tone` lit by `light` on a background of grey-green stripes under the same light, with
// shading across the hand and noise: nothing about the colours is eq. (1)'s.
cv::Mat scene(const cv::Mat& shape, const Tone& tone, const Light& light) {
  cv::Mat img(shape.size(), CV_8UC3);
  cv::RNG rng(7);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const bool skin = shape.at<uchar>(y, x) != 0;
      const cv::Vec3d base =
          skin ? tone.bgr * (0.8 + 0.4 * x / img.cols)
               : ((x / 24) % 2 ? cv::Vec3d(120, 140, 110) : cv::Vec3d(80, 95, 90));
      cv::Vec3b& px = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)
        px[c] = cv::saturate_cast<uchar>(base[c] * light.gain[c] + rng.gaussian(4));
    }
  return img;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni ? static_cast<double>(inter) / uni : 1.0;
}

const Tone kTones[] = {
    {"light", {150, 170, 225}}, {"medium", {95, 125, 180}}, {"dark", {45, 60, 95}}};
const Light kLights[] = {{"white", {1, 1, 1}},
                         {"blue", {1.3, 1.0, 0.7}},
                         {"orange", {0.6, 0.9, 1.25}},
                         {"green", {0.8, 1.25, 0.8}}};

}  // namespace

TEST(BoxSkinMask, SegmentsEveryToneUnderEveryLightInsideItsBox) {
  const cv::Size size(400, 320);
  const cv::Mat shape = hand_shape(size, {180, 200});
  const cv::Rect box = cv::boundingRect(shape) + cv::Size(20, 20) - cv::Point(10, 10);
  int eq1_failures = 0;
  for (const Tone& tone : kTones)
    for (const Light& light : kLights) {
      const cv::Mat img = scene(shape, tone, light);
      hf::NodeRunner r("type: box_skin_mask");
      r.set("image", img);
      r.set("boxes", hf::HandBoxes{{box}});
      r.step();
      const cv::Mat& m = r.output("mask").get<cv::Mat>();
      ASSERT_EQ(m.type(), CV_8UC1);
      ASSERT_EQ(m.size(), size);
      EXPECT_GE(iou(m, shape), 0.9) << tone.name << " skin, " << light.name << " light";
      EXPECT_EQ(cv::countNonZero(m(cv::Rect(0, 0, size.width, box.y))), 0);  // outside the box
      hf::nodes::SkinMaskParams eq1;
      eq1.open_px = eq1.close_px = 0;
      cv::Mat fixed = hf::nodes::skin_mask_ycbcr(img, eq1);
      cv::Mat in_box = cv::Mat::zeros(size, CV_8UC1);
      fixed(box).copyTo(in_box(box));
      eq1_failures += iou(in_box, shape) < 0.5;
    }
  // The constructed cases are ones the fixed box cannot do (else the test would show nothing).
  EXPECT_GE(eq1_failures, 6);
}

TEST(BoxSkinMask, ColourModelAloneMatchesTheNodeWithoutRefinement) {
  const cv::Mat shape = hand_shape({400, 320}, {180, 200});
  const cv::Rect box = cv::boundingRect(shape) + cv::Size(20, 20) - cv::Point(10, 10);
  const cv::Mat img = scene(shape, kTones[1], kLights[2]);
  hf::nodes::BoxSkinMaskParams p;
  p.refine_iterations = 0;
  const cv::Mat node = hf::nodes::box_skin_mask(img, {box}, p);
  const cv::Mat direct = hf::nodes::box_colour_posterior(img, box, {box}, p);
  EXPECT_EQ(cv::countNonZero(node(box) != direct), 0);
  EXPECT_GE(iou(node, shape), 0.85);
}

TEST(BoxSkinMask, NoBoxIsAnEmptyMaskAndBadInputIsAnError) {
  const cv::Mat img(120, 160, CV_8UC3, cv::Scalar(90, 120, 170));
  hf::NodeRunner r("type: box_skin_mask");
  r.set("image", img);
  r.step();  // boxes empty
  EXPECT_EQ(cv::countNonZero(r.output("mask").get<cv::Mat>()), 0);
  r.set("image", img);
  r.set("boxes", hf::HandBoxes{{cv::Rect(500, 500, 20, 20)}});  // outside the image
  r.step();
  EXPECT_EQ(cv::countNonZero(r.output("mask").get<cv::Mat>()), 0);
  hf::NodeRunner grey("type: box_skin_mask");
  grey.set("image", cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)));
  EXPECT_THROW(grey.step(), std::exception);
  hf::NodeRunner empty("type: box_skin_mask");
  empty.set("image", cv::Mat());
  EXPECT_THROW(empty.step(), std::exception);
}

TEST(SkinHandBoxes, LargestComponentsFirstGrownAndClippedSmallOnesDropped) {
  cv::Mat m = cv::Mat::zeros(200, 300, CV_8UC1);
  m(cv::Rect(10, 20, 50, 100)).setTo(255);   // 5000 px
  m(cv::Rect(200, 50, 80, 100)).setTo(255);  // 8000 px
  m(cv::Rect(120, 180, 5, 5)).setTo(255);    // 25 px: below 1% of 60000
  hf::NodeRunner r("type: skin_hand_boxes\nparams: { grow_frac: 0.1, max_hands: 3 }");
  r.set("mask", m);
  r.step();
  const auto& b = r.output("boxes").get<hf::HandBoxes>().boxes;
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], cv::Rect(190, 40, 100, 120));  // grown by 10 px on every side
  EXPECT_EQ(b[1], cv::Rect(0, 10, 70, 120));     // grown by 10, clipped at x = 0
  r.set("mask", cv::Mat(cv::Mat::zeros(200, 300, CV_8UC1)));
  r.step();
  EXPECT_TRUE(r.output("boxes").empty());  // no hand, no invented box
}

TEST(HandBoxFiles, ReadsOneBoxPerLineAndNamesTheFileOnABadLine) {
  const auto dir = std::filesystem::temp_directory_path() / "hf_hand_box_files_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "01.txt") << "10 20 30 40\n\n5\t6 7 8\n";
  std::ofstream(dir / "02.txt") << "1 2 3\n";
  EXPECT_EQ(hf::nodes::read_hand_boxes((dir / "01.txt").string()).boxes,
            (std::vector<cv::Rect>{{10, 20, 30, 40}, {5, 6, 7, 8}}));
  try {
    hf::nodes::read_hand_boxes((dir / "02.txt").string());
    FAIL() << "a line of three numbers was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("02.txt' line 1"), std::string::npos) << e.what();
  }
  hf::NodeRunner r("type: hand_box_files\nparams: { glob: \"" + (dir / "0*.txt").string() + "\" }");
  r.set("image", cv::Mat(30, 35, CV_8UC3, cv::Scalar(0)));
  r.step();  // frame 0: 01.txt, clipped to the 35x30 image
  EXPECT_EQ(r.output("boxes").get<hf::HandBoxes>().boxes,
            (std::vector<cv::Rect>{{10, 20, 25, 10}, {5, 6, 7, 8}}));
  r.set("image", cv::Mat(30, 35, CV_8UC3, cv::Scalar(0)));
  EXPECT_THROW(r.step(), std::exception);  // frame 1: 02.txt is malformed
  std::filesystem::remove_all(dir);
}
