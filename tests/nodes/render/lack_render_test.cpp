#include <gtest/gtest.h>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {
namespace {

TEST(LackOverlay, DrawsPalmAndTipsAndPlacesTheModelBeside) {
  NodeRunner r("type: lack_overlay");
  NumberedFingers f;
  f.initialised = true;
  f.palm = {{100, 120}, 30, 700};
  f.finger[2].visible = true;
  f.finger[2].joint = {100, 90};
  f.finger[2].tip = {100, 40};
  r.set("image", cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0)));
  r.set("fingers", f);
  r.set("model", cv::Mat(120, 80, CV_8UC3, cv::Scalar(10, 20, 30)));
  r.step();
  const cv::Mat& out = r.output("image").get<cv::Mat>();
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.size(), cv::Size(320 + 160, 240));
  EXPECT_EQ(out.at<cv::Vec3b>(120, 100), cv::Vec3b(255, 255, 255)) << "palm centre";
  EXPECT_EQ(out.at<cv::Vec3b>(40, 100), cv::Vec3b(80, 80, 255)) << "finger 2's tip colour";
  EXPECT_EQ(out.at<cv::Vec3b>(100, 400), cv::Vec3b(10, 20, 30)) << "the model on the right";
}

TEST(LackOverlay, ColourMapsDepthAndRejectsOtherTypes) {
  NodeRunner r("type: lack_overlay");
  cv::Mat depth(100, 100, CV_16UC1, cv::Scalar(700));
  depth(cv::Rect(0, 0, 10, 10)).setTo(0);
  r.set("image", depth);
  r.step();
  const cv::Mat& out = r.output("image").get<cv::Mat>();
  EXPECT_EQ(out.size(), depth.size());
  EXPECT_EQ(out.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 0)) << "no reading is black";
  EXPECT_NE(out.at<cv::Vec3b>(50, 50), cv::Vec3b(0, 0, 0));
  r.set("image", cv::Mat(10, 10, CV_32FC1));
  EXPECT_THROW(r.step(), std::exception);
  NodeRunner empty("type: lack_overlay");
  EXPECT_THROW(empty.step(), std::exception) << "empty image";
}

}  // namespace
}  // namespace hf::lack
