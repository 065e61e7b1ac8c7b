#include "nodes/quality/blur_gate.hpp"

#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/quality/quality_types.hpp"

namespace hf::nodes {

NodeSpec BlurGate::spec() {
  return SpecBuilder<BlurGate>("blur_gate", "quality")
      .summary("Rejects blurred frames: variance of the Laplacian below a threshold.")
      .reference("002_... (ESP32 first-person system), Sec. II-A")
      .input<cv::Mat>("image", "8UC3 or 8UC1 frame", {"8UC3", "8UC1"})
      .output<cv::Mat>("image", "the frame, only when sharp enough")
      .output<FrameQuality>("quality", "score, threshold and verdict")
      .param(&Params::min_variance, "min_variance", "smallest Laplacian variance of a sharp frame",
             0, 1e9)
      .parallel()
      .example(
          "- id: blur\n  type: blur_gate\n  inputs: { image: camera.frame }\n"
          "  params: { min_variance: 120 }")
      .build();
}

double laplacian_variance(const cv::Mat& image) {
  cv::Mat grey, lap;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  cv::Laplacian(grey, lap, CV_64F);
  cv::Scalar mean, dev;
  cv::meanStdDev(lap, mean, dev);
  return dev[0] * dev[0];
}

void BlurGate::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  FrameQuality q;
  q.gate = "blur";
  q.score = laplacian_variance(img);
  q.threshold = p_.min_variance;
  q.accepted = q.score >= p_.min_variance;
  if (!q.accepted) {
    std::ostringstream s;
    s << "blurred: Laplacian variance " << q.score << " < " << p_.min_variance;
    q.reason = s.str();
  } else {
    ctx.emit("image", img);
  }
  ctx.emit("quality", std::move(q));
}

HF_REGISTER_NODE(BlurGate)

}  // namespace hf::nodes
