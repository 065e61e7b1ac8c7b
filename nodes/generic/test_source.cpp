#include "nodes/generic/test_source.hpp"
#include "core/registry.hpp"

#include <chrono>
#include <opencv2/core.hpp>
#include <thread>

#include "core/profiler.hpp"

namespace hf::nodes {

NodeSpec TestSource::spec() {
  return SpecBuilder<TestSource>("test_source", "generic")
      .summary(
          "A synthetic image stream for tests and benchmarks: a moving gradient, a checkerboard, "
          "seeded noise or black frames.")
      .output<cv::Mat>("image", "8UC3 frame of width x height", {"8UC3"})
      .param(&Params::frames, "frames", "number of frames before the stream ends", 0, 1e12)
      .param(&Params::width, "width", "frame width in pixels", 1, 16384)
      .param(&Params::height, "height", "frame height in pixels", 1, 16384)
      .param(&Params::fps, "fps", "frame rate (media time; with live, the capture pace)", 0.001,
             1e6)
      .choice(&Params::pattern, "pattern", "what the frames show",
              {"gradient", "checker", "noise", "black"})
      .param(&Params::seed, "seed", "seed of the noise pattern", 0, 1e12)
      .param(&Params::live, "live",
             "behave as a live camera: pace at fps; overflow defaults to drop_oldest")
      .example(
          "- id: src\n  type: test_source\n  params: { frames: 100, width: 320, height: 240, "
          "pattern: checker }")
      .build();
}

void TestSource::process(ProcessContext& ctx) {
  if (next_ >= p_.frames) return ctx.end_of_stream();
  if (p_.live) {  // pace like a camera: frame k is ready at start + k / fps
    if (start_ns_ == 0) start_ns_ = now_ns();
    const int64_t due = start_ns_ + static_cast<int64_t>(next_ * 1e9 / p_.fps);
    const int64_t wait = due - now_ns();
    // A stop (Ctrl-C) ends the wait at once: a slow camera never holds up the shutdown.
    if (wait > 0 &&
        !ctx.wait_until(std::chrono::steady_clock::now() + std::chrono::nanoseconds(wait)))
      return ctx.end_of_stream();
  }
  cv::Mat img(p_.height, p_.width, CV_8UC3);
  const int k = static_cast<int>(next_ % 256);
  if (p_.pattern == "black") {
    img.setTo(cv::Scalar::all(0));
  } else if (p_.pattern == "noise") {
    cv::RNG rng(static_cast<uint64_t>(p_.seed) * 1000003u + next_);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  } else if (p_.pattern == "checker") {
    const int cell = std::max(1, std::min(p_.width, p_.height) / 8);
    for (int y = 0; y < img.rows; ++y) {
      auto* row = img.ptr<cv::Vec3b>(y);
      for (int x = 0; x < img.cols; ++x) {
        const bool on = (((x + k) / cell) + (y / cell)) % 2;
        row[x] = on ? cv::Vec3b(230, 230, 230) : cv::Vec3b(25, 25, 25);
      }
    }
  } else {
    for (int y = 0; y < img.rows; ++y) {
      auto* row = img.ptr<cv::Vec3b>(y);
      for (int x = 0; x < img.cols; ++x)
        row[x] =
            cv::Vec3b(static_cast<uchar>(x + k), static_cast<uchar>(y + k), static_cast<uchar>(k));
    }
  }
  ctx.set_media_time(next_ / p_.fps);
  ctx.emit("image", std::move(img));
  ++next_;
}

HF_REGISTER_NODE(TestSource)

}  // namespace hf::nodes
