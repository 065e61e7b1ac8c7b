#include "nodes/preprocess/to_grey.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec ToGrey::spec() {
  return SpecBuilder<ToGrey>("to_grey", "preprocess")
      .summary("BGR to grey (0.299 R + 0.587 G + 0.114 B).")
      .reference("002_... (ESP32 first-person system), Sec. II-A, Pre-Processing")
      .input<cv::Mat>("image", "8UC3 BGR or 8UC1 image", {"8UC3", "8UC1"})
      .output<cv::Mat>("image", "8UC1 grey image", {"8UC1"})
      .parallel()
      .example("- id: grey\n  type: to_grey\n  inputs: { image: sharpen.image }")
      .build();
}

void ToGrey::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  if (img.type() == CV_8UC1) return ctx.emit("image", img);
  check_mat(img, CV_8UC3, "input 'image'");
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  ctx.emit("image", std::move(grey));
}

HF_REGISTER_NODE(ToGrey)

}  // namespace hf::nodes
