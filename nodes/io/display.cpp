#include "nodes/io/display.hpp"
#include "core/registry.hpp"

#include <cstdlib>
#include <opencv2/highgui.hpp>

namespace hf::nodes {

NodeSpec Display::spec() {
  return SpecBuilder<Display>("display", "io")
      .summary("Shows images in a HighGUI window; needs a display.")
      .input<cv::Mat>("image", "the image to show; empty packets are skipped")
      .param(&Params::title, "title", "window title")
      .param(&Params::wait_ms, "wait_ms", "cv::waitKey delay per frame in ms", 1, 10000)
      .example(
          "- id: show\n  type: display\n  inputs: { image: { from: render.overlay, overflow: "
          "drop_oldest, "
          "capacity: 1 } }")
      .build();
}

void Display::open(const NodeEnv&) {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if ((!d || !*d) && (!w || !*w))
    throw ConfigError("display: no display (DISPLAY and WAYLAND_DISPLAY are not set)");
  cv::namedWindow(p_.title, cv::WINDOW_AUTOSIZE);
  opened_ = true;
}

void Display::process(ProcessContext& ctx) {
  const cv::Mat* img = ctx.get<cv::Mat>("image");
  if (!img || img->empty()) return;
  cv::imshow(p_.title, *img);
  cv::waitKey(p_.wait_ms);
}

void Display::close() {
  if (opened_) cv::destroyWindow(p_.title);
  opened_ = false;
}

HF_REGISTER_NODE(Display)

}  // namespace hf::nodes
