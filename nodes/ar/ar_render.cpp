#include "nodes/ar/ar_render.hpp"

#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::nodes {

NodeSpec ArRender::spec() {
  return SpecBuilder<ArRender>("ar_render", "ar")
      .summary(
          "Draws the 5 cm cube and 10 cm axes at the hand pose (and the hand features) into "
          "the rectified left image.")
      .reference("Ng, Tan, Wong, Sec. IV, Fig. 6")
      .input<cv::Mat>("image", "8UC3 rectified left image", {"8UC3"})
      .optional_input<HandFramePose>("pose", "hand pose with projected cube and axes")
      .optional_input<HandFeatures2D>("features", "left-view features to mark")
      .output<cv::Mat>("image", "8UC3 augmented image", {"8UC3"})
      .takes("image")
      .param(&Params::thickness, "thickness", "line thickness (px)", 1, 20)
      .parallel()
      .example(
          "- id: render\n  type: ar_render\n  inputs: { image: rect_left.image, pose: "
          "pose.pose, features: features_left.features }")
      .build();
}

void ArRender::process(ProcessContext& ctx) {
  // Drawn into the input itself where the graph allows it (the last reader of the rectified
  // view, as in ng2014_stereo_ar.yaml), else into a copy.
  cv::Mat out = writable_mat(ctx, "image", CV_8UC3);
  const int t = p_.thickness;
  if (const auto* f = ctx.get<HandFeatures2D>("features")) {
    for (const auto& d : f->defects) cv::circle(out, d, 4, {255, 255, 0}, cv::FILLED);
    for (size_t i = 0; i < f->tips.size(); ++i) {
      cv::circle(out, f->tips[i], 5, {0, 255, 255}, cv::FILLED);
      if (static_cast<int>(i) == f->thumb || static_cast<int>(i) == f->middle)
        cv::circle(out, f->tips[i], 10, {255, 255, 255}, 1);
    }
    cv::circle(out, f->palm, static_cast<int>(f->palm_radius), {255, 0, 255}, 1);
    cv::circle(out, f->palm, 4, {255, 0, 255}, cv::FILLED);
  }
  if (const auto* p = ctx.get<HandFramePose>("pose")) {
    const auto& c = p->cube2d;
    const auto line = [&](int a, int b, cv::Scalar col) {
      cv::line(out, c[a], c[b], col, t, cv::LINE_AA);
    };
    for (int i = 0; i < 4; ++i) {
      line(i, (i + 1) % 4, {0, 200, 255});
      line(i + 4, (i + 1) % 4 + 4, {0, 200, 255});
      line(i, i + 4, {0, 200, 255});
    }
    const cv::Scalar colours[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
    for (int a = 0; a < 3; ++a)
      cv::arrowedLine(out, p->axes2d[0], p->axes2d[a + 1], colours[a], t, cv::LINE_AA, 0, 0.05);
  }
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(ArRender)

}  // namespace hf::nodes
