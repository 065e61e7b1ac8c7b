#include "nodes/render/lack_overlay.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

#include "core/registry.hpp"

namespace hf::lack {
namespace {

const cv::Scalar kFingerColor[kFingers] = {
    {255, 80, 80}, {80, 255, 80}, {80, 80, 255}, {0, 220, 255}, {255, 0, 255}};

}  // namespace

NodeSpec Overlay::spec() {
  return SpecBuilder<Overlay>("lack_overlay", "render")
      .summary(
          "Overlay of palm circle, clusters, base joints and numbered fingertips, beside the "
          "3D model render.")
      .reference("Lack 2014, Fig. 1.2(b), Fig. 3.17, Sec. 3.1.2")
      .input<cv::Mat>("image", "8UC3 colour image, or 16UC1 depth in mm", {"8UC3", "16UC1"})
      .optional_input<NumberedFingers>("fingers", "numbered fingers with the palm")
      .optional_input<FingerClusters>("clusters", "finger clusters")
      .optional_input<cv::Mat>("model", "8UC3 render of the 3D model, placed on the right",
                               {"8UC3"})
      .output<cv::Mat>("image", "8UC3 overlay (with the model on the right when connected)",
                       {"8UC3"})
      .takes("image")
      .param(&Params::depth_max_mm, "depth_max_mm", "depth mapped to the end of the colour map", 1,
             100000)
      .parallel()
      .example(
          "- id: overlay\n  type: lack_overlay\n"
          "  inputs: { image: camera.color, fingers: kalman.fingers, clusters: "
          "clusters.clusters,\n            model: simulation.image }")
      .build();
}

void Overlay::process(ProcessContext& ctx) {
  const cv::Mat& in = require_mat(ctx, "image");
  cv::Mat img;
  if (in.type() == CV_8UC3) {
    img = writable_mat(ctx, "image");  // no copy where the graph allows it; `in` dangles after
  } else if (in.type() == CV_16UC1) {
    cv::Mat g;
    in.convertTo(g, CV_8UC1, -255.0 / p_.depth_max_mm, 255);
    g.setTo(0, in == 0);
    cv::applyColorMap(g, img, cv::COLORMAP_JET);
    img.setTo(cv::Scalar::all(0), in == 0);
  } else {
    check_mat(in, CV_8UC3, "input 'image'");
  }
  if (const FingerClusters* c = ctx.get<FingerClusters>("clusters"))
    for (size_t k = 0; k < c->clusters.size(); ++k)
      for (const cv::Point& q : c->clusters[k].points)
        if (q.inside(cv::Rect(0, 0, img.cols, img.rows)))
          img.at<cv::Vec3b>(q) = img.at<cv::Vec3b>(q) / 2 + cv::Vec3b(0, 100, 100);
  if (const NumberedFingers* f = ctx.get<NumberedFingers>("fingers")) {
    cv::circle(img, f->palm.center, cvRound(f->palm.radius), {255, 255, 255}, 1, cv::LINE_AA);
    cv::circle(img, f->palm.center, 3, {255, 255, 255}, cv::FILLED);
    for (int k = 0; k < kFingers; ++k) {
      const NumberedFinger& g = f->finger[k];
      if (!g.visible) continue;
      cv::line(img, g.joint, g.tip, kFingerColor[k], 1, cv::LINE_AA);
      cv::circle(img, g.joint, 3, {0, 255, 0}, cv::FILLED);
      cv::circle(img, g.tip, 4, kFingerColor[k], cv::FILLED);
      cv::putText(img, std::to_string(k), g.tip + cv::Point2f(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  kFingerColor[k], 1, cv::LINE_AA);
    }
  }
  if (const cv::Mat* model = ctx.get<cv::Mat>("model")) {
    check_mat(*model, CV_8UC3, "input 'model'");
    cv::Mat side;
    const double s = static_cast<double>(img.rows) / model->rows;
    cv::resize(*model, side, cv::Size(cvRound(model->cols * s), img.rows));
    cv::hconcat(img, side, img);
  }
  ctx.emit("image", std::move(img));
}

HF_REGISTER_NODE(Overlay)

}  // namespace hf::lack
