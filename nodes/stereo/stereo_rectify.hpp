// stereo_rectify: undistortion + rectification of one view of the stereo pair (Ng, Tan, Wong,
// 000_..., Sec. III-A, Fig. 2): remap with maps computed once at open() from the calibration
// (initUndistortRectifyMap with M/D and R1,P1 for the left or R2,P2 for the right camera). One
// instance per view, so the two views run in parallel.
// interpolation: linear (colour images) or nearest (a skin mask thresholded on the raw view: a
// 1-channel remap with maps rounded to the nearest pixel, so the mask stays binary; cheaper than
// rectifying the colour view when only the mask is needed).
//
// Inputs: image (Mat 8UC3 or 8UC1, the calibrated size)   Outputs: image (Mat, same type,
// rectified) Parameters: calibration (OpenCV YAML, see calibration_file.hpp for how it is found),
// view,
//   interpolation
//
//   - id: rect_left
//     type: stereo_rectify
//     inputs: { image: camera.left }
//     params: { calibration: stereo_rig.yml, view: left }
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/node.hpp"

namespace hf::nodes {

struct StereoRectifyParams {
  std::string calibration = "stereo_rig.yml";
  std::string view = "left";
  std::string interpolation = "linear";
};

class StereoRectify final : public Node {
 public:
  using Params = StereoRectifyParams;
  static NodeSpec spec();
  explicit StereoRectify(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  cv::Mat map1_, map2_;
  cv::Size size_;
};

}  // namespace hf::nodes
