// test_source: a synthetic image stream for tests and benchmarks (like GStreamer's
// videotestsrc). Each frame is a freshly allocated image (packets are immutable).
//
// Outputs: image (Mat 8UC3, width x height)
// Parameters: frames, width, height, fps, pattern (gradient|checker|noise|black), seed,
//   live (pace frames at `fps` like a camera; the scheduler then drops the oldest frames when
//   the graph is behind).
//
//   - id: src
//     type: test_source
//     params: { frames: 100, width: 320, height: 240, pattern: checker }
#pragma once

#include <cstdint>
#include <string>

#include "core/mat.hpp"

namespace hf::nodes {

struct TestSourceParams {
  int64_t frames = 300;
  int width = 640;
  int height = 480;
  double fps = 30;
  std::string pattern = "gradient";
  int64_t seed = 1;
  bool live = false;
};

class TestSource final : public Node {
 public:
  using Params = TestSourceParams;
  static NodeSpec spec();
  explicit TestSource(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override {
    next_ = 0;
    start_ns_ = 0;
  }
  bool live() const override { return p_.live; }
  int64_t expected_frames() const override { return p_.frames; }

 private:
  Params p_;
  int64_t next_ = 0;
  int64_t start_ns_ = 0;
};

}  // namespace hf::nodes
