// The example plugin loads through the engine's plugin mechanism, registers, and runs.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/graph_config.hpp"
#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "core/plugin.hpp"
#include "core/scheduler.hpp"

namespace {

const std::string kPlugin = std::string(HANDFLOW_PLUGIN_DIR) + "/example_plugin.so";

TEST(ExamplePlugin, LoadsRegistersAndInvertsImages) {
  hf::load_plugin(kPlugin);
  ASSERT_NE(hf::Registry::global().find("example_invert"), nullptr);
  hf::load_plugin(kPlugin);  // loading twice is harmless

  hf::NodeRunner r("type: example_invert");
  cv::Mat img(3, 5, CV_8UC3, cv::Scalar(10, 20, 30));
  r.set("image", img);
  r.step();
  const cv::Mat& out = r.output("image").get<cv::Mat>();
  EXPECT_EQ(cv::norm(out, cv::Mat(3, 5, CV_8UC3, cv::Scalar(245, 235, 225)), cv::NORM_INF), 0);

  r.set("image", cv::Mat(2, 2, CV_32FC1, cv::Scalar(1)));
  EXPECT_THROW(r.step(), hf::RuntimeError);
}

TEST(ExamplePlugin, RunsInsideAGraphLoadedFromTheGraphFile) {
  hf::GraphConfig g = hf::parse_graph("graph: p\nplugins: [" + kPlugin + R"(]
nodes:
  - { id: src, type: test_source, params: { frames: 10, width: 8, height: 8 } }
  - { id: inv, type: example_invert, inputs: { image: src.image } }
  - { id: sink, type: null_sink, inputs: { in: inv.image } }
)",
                                      "p.yaml");
  ASSERT_EQ(g.plugins.size(), 1u);
  for (const auto& p : g.plugins) hf::load_plugin(p);
  hf::Scheduler s(hf::validate(g, hf::Registry::global()), {});
  const hf::RunReport rep = s.run();
  EXPECT_TRUE(rep.error.empty()) << rep.error;
  EXPECT_EQ(rep.frames_total, 10u);
}

}  // namespace
