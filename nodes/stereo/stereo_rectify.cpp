#include "nodes/stereo/stereo_rectify.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/stereo/calibration_file.hpp"

namespace hf::nodes {

NodeSpec StereoRectify::spec() {
  return SpecBuilder<StereoRectify>("stereo_rectify", "stereo")
      .summary("Undistorts and rectifies one view of a calibrated stereo pair (maps built once).")
      .reference("Ng, Tan, Wong, Sec. III-A (undistortion and rectification, Fig. 2)")
      .input<cv::Mat>("image", "8UC3 (or 8UC1) raw view of the calibrated size")
      .output<cv::Mat>("image", "rectified view, the input's type")
      .param(
          &Params::calibration, "calibration",
          "stereo calibration YAML; relative: first under the run's output folder, then as given")
      .choice(&Params::view, "view", "which camera this instance rectifies", {"left", "right"})
      .choice(&Params::interpolation, "interpolation",
              "linear (images) or nearest (masks: stays binary)", {"linear", "nearest"})
      .parallel()
      .example(
          "- id: rect_left\n  type: stereo_rectify\n  inputs: { image: camera.left }\n"
          "  params: { calibration: stereo_rig.yml, view: left }")
      .build();
}

void StereoRectify::open(const NodeEnv& env) {
  const synth::StereoRig rig = load_calibration(p_.calibration, env);
  const bool left = p_.view == "left";
  size_ = rig.size;
  if (p_.interpolation == "nearest") {
    // Fixed-point maps hold floor(x) in map1; nearest needs the rounded position.
    cv::Mat mx, my;
    cv::initUndistortRectifyMap(left ? rig.M1 : rig.M2, left ? rig.D1 : rig.D2,
                                left ? rig.R1 : rig.R2, left ? rig.P1 : rig.P2, size_, CV_32FC1, mx,
                                my);
    cv::convertMaps(mx, my, map1_, map2_, CV_16SC2, true);
  } else {
    cv::initUndistortRectifyMap(left ? rig.M1 : rig.M2, left ? rig.D1 : rig.D2,
                                left ? rig.R1 : rig.R2, left ? rig.P1 : rig.P2, size_, CV_16SC2,
                                map1_, map2_);
  }
}

void StereoRectify::process(ProcessContext& ctx) {
  const cv::Mat& in = require_mat(ctx, "image");
  if (in.type() != CV_8UC3 && in.type() != CV_8UC1)
    throw RuntimeError("input 'image': expected an 8UC3 or 8UC1 image, got " + describe_mat(in));
  if (in.size() != size_)
    throw RuntimeError("input 'image': expected " + std::to_string(size_.width) + "x" +
                       std::to_string(size_.height) + " (the calibrated size), got " +
                       describe_mat(in));
  cv::Mat out;
  if (p_.interpolation == "nearest") {
    cv::remap(in, out, map1_, cv::noArray(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  } else {
    cv::remap(in, out, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  }
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(StereoRectify)

}  // namespace hf::nodes
