// test_source, identity, null_sink through the NodeRunner.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "nodes/generic/null_sink.hpp"

namespace {

TEST(TestSource, EmitsTheRequestedFramesThenEnds) {
  hf::NodeRunner r(
      "type: test_source\nparams: { frames: 3, width: 7, height: 5, pattern: gradient, fps: 10 }");
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.step());
    const cv::Mat& m = r.output("image").get<cv::Mat>();
    EXPECT_EQ(m.size(), cv::Size(7, 5));
    EXPECT_EQ(m.type(), CV_8UC3);
    EXPECT_EQ(m.at<cv::Vec3b>(4, 6), cv::Vec3b(6 + i, 4 + i, i));  // gradient: (x + k, y + k, k)
  }
  EXPECT_FALSE(r.step());
  EXPECT_EQ(r.frame(), 3);
}

TEST(TestSource, NoiseIsDeterministicPerSeedAndResetRestarts) {
  hf::NodeRunner a("type: test_source\nparams: { pattern: noise, seed: 5, width: 16, height: 16 }");
  hf::NodeRunner b("type: test_source\nparams: { pattern: noise, seed: 5, width: 16, height: 16 }");
  a.step();
  b.step();
  const cv::Mat first = a.output("image").get<cv::Mat>();
  EXPECT_EQ(cv::norm(first, b.output("image").get<cv::Mat>(), cv::NORM_INF), 0);
  a.step();
  EXPECT_GT(cv::norm(first, a.output("image").get<cv::Mat>(), cv::NORM_INF), 0);
  a.reset();
  a.step();
  EXPECT_EQ(cv::norm(first, a.output("image").get<cv::Mat>(), cv::NORM_INF), 0);
}

TEST(Identity, PassesThePacketWithoutCopying) {
  hf::NodeRunner r("type: identity");
  cv::Mat m(4, 4, CV_8UC1, cv::Scalar(9));
  r.set("in", m);
  r.step();
  const cv::Mat& out = r.output("out").get<cv::Mat>();
  EXPECT_EQ(out.data, m.data);  // the same buffer, refcounted
  r.step();                     // nothing set: empty in, empty out
  EXPECT_TRUE(r.output("out").empty());
}

TEST(NullSink, CountsPacketsAndEmptyOnes) {
  hf::NodeRunner r("type: null_sink");
  r.set("in", int64_t{3});
  r.step();
  r.step();
  auto& sink = dynamic_cast<hf::nodes::NullSink&>(r.node());
  EXPECT_EQ(sink.received(), 2);
  EXPECT_EQ(sink.empty_packets(), 1);
}

TEST(NodeRunner, RejectsUnknownTypesPortsAndParams) {
  EXPECT_THROW(hf::NodeRunner("type: no_such_node"), hf::ConfigError);
  EXPECT_THROW(hf::NodeRunner("type: identity\nparams: { work: 1 }"), hf::ConfigError);
  EXPECT_THROW(hf::NodeRunner("type: identity\nparams: { work_us: -1 }"), hf::ConfigError);
  hf::NodeRunner r("type: identity");
  EXPECT_THROW(r.set("nope", int64_t{1}), hf::ConfigError);
  EXPECT_THROW(r.output("nope"), hf::ConfigError);
}

TEST(Packet, TypedAccessAndJson) {
  const hf::Packet p = hf::Packet::make(int64_t{42}, {3, 0, 0.1});
  EXPECT_EQ(p.get<int64_t>(), 42);
  EXPECT_THROW(p.get<double>(), hf::RuntimeError);
  EXPECT_EQ(p.to_json()["value"], 42);
  EXPECT_EQ(p.to_json()["frame"], 3);
  const hf::Packet m = hf::Packet::make(cv::Mat(2, 3, CV_16UC1), {0, 0, 0});
  EXPECT_EQ(m.to_json()["value"]["type"], "CV_16UC1");
  EXPECT_TRUE(hf::Packet::empty({1, 0, 0}).to_json()["value"].is_null());
}

}  // namespace
