#include "nodes/quality/noise_gate.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/quality/quality_types.hpp"

namespace hf::nodes {

NodeSpec NoiseGate::spec() {
  return SpecBuilder<NoiseGate>("noise_gate", "quality")
      .summary("Rejects noisy frames: high-frequency residual above factor x the reference mean.")
      .reference("002_... (ESP32 first-person system), Sec. II-A")
      .input<cv::Mat>("image", "8UC3 or 8UC1 frame", {"8UC3", "8UC1"})
      .output<cv::Mat>("image", "the frame, only when not too noisy")
      .output<FrameQuality>("quality", "score, threshold and verdict")
      .param(&Params::factor, "factor", "noisy above this multiple of the reference mean", 0, 100)
      .param(&Params::blur_ksize, "blur_ksize", "Gaussian kernel size of the smooth copy (odd)", 3,
             31)
      .path(&Params::reference_glob, "reference_glob",
            "images whose mean residual is the reference (\"\" = running mean)", PathRole::input)
      .example(
          "- id: noise\n  type: noise_gate\n  inputs: { image: boards.left }\n"
          "  params: { factor: 1.10, reference_glob: \"calibration/*.jpg\" }")
      .check([](const Params& p) { return rules::odd("blur_ksize", p.blur_ksize); })
      .build();
}

NoiseGate::NoiseGate(const Params& p) : p_(p) {}

double high_frequency_residual(const cv::Mat& image, int blur_ksize) {
  cv::Mat grey, smooth, residual;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  cv::GaussianBlur(grey, smooth, {blur_ksize, blur_ksize}, 0);
  cv::absdiff(grey, smooth, residual);
  return cv::mean(residual)[0];
}

void NoiseGate::open(const NodeEnv&) {
  if (p_.reference_glob.empty() || reference_ >= 0) return;
  std::vector<cv::String> files;
  cv::glob(p_.reference_glob, files, false);
  double sum = 0;
  int n = 0;
  for (const auto& f : files) {
    const cv::Mat img = cv::imread(f, cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;
    sum += high_frequency_residual(img, p_.blur_ksize);
    ++n;
  }
  if (n == 0) throw RuntimeError("noise_gate: no images match '" + p_.reference_glob + "'");
  reference_ = sum / n;
}

void NoiseGate::reset() {
  sum_ = 0;
  n_ = 0;
}

void NoiseGate::process(ProcessContext& ctx) {
  const cv::Mat& img = require_mat(ctx, "image");
  FrameQuality q;
  q.gate = "noise";
  q.score = high_frequency_residual(img, p_.blur_ksize);
  sum_ += q.score;
  ++n_;
  const double ref = reference_ >= 0 ? reference_ : sum_ / n_;
  q.threshold = p_.factor * ref;
  q.accepted = q.score <= q.threshold;
  if (!q.accepted) {
    std::ostringstream s;
    s << "noisy: residual " << q.score << " > " << p_.factor << " x " << ref;
    q.reason = s.str();
  } else {
    ctx.emit("image", img);
  }
  ctx.emit("quality", std::move(q));
}

HF_REGISTER_NODE(NoiseGate)

}  // namespace hf::nodes
