// A minimal plugin: one node, `example_invert`, registered through the plugin entry point.
// Copy this folder to start a plugin of your own (see plugins/example/README.md).
#include <opencv2/core.hpp>

#include "core/mat.hpp"
#include "core/plugin.hpp"

namespace {

// example_invert: 255 - pixel, for 8-bit images of any channel count.
struct InvertParams {
  bool skip = false;
};

class Invert final : public hf::Node {
 public:
  using Params = InvertParams;
  static hf::NodeSpec spec() {
    return hf::SpecBuilder<Invert>("example_invert", "example")
        .summary("Plugin example: inverts an 8-bit image (255 - value).")
        .input<cv::Mat>("image", "8-bit image")
        .output<cv::Mat>("image", "the inverted image")
        .param(&Params::skip, "skip", "pass the image through unchanged")
        .parallel()
        .example(
            "plugins: [../build/plugins/example_plugin.so]\nnodes:\n  - id: inv\n    type: "
            "example_invert\n"
            "    inputs: { image: src.image }")
        .build();
  }
  explicit Invert(const Params& p) : p_(p) {}
  void process(hf::ProcessContext& ctx) override {
    const cv::Mat& in = hf::require_mat(ctx, "image");
    if (in.depth() != CV_8U)
      throw hf::RuntimeError("input 'image': expected 8-bit, got " + hf::describe_mat(in));
    if (p_.skip) return ctx.emit("image", ctx.input(0));
    cv::Mat out;
    cv::bitwise_not(in, out);
    ctx.emit("image", std::move(out));
  }

 private:
  Params p_;
};

}  // namespace

HF_PLUGIN_ENTRY(host) {
  host.add(Invert::spec());
}
