#include "nodes/screen/screen_pose.hpp"

#include <opencv2/calib3d.hpp>

#include "core/registry.hpp"
#include "nodes/calib/calibration_reader.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::nodes {

NodeSpec ScreenPoseNode::spec() {
  return SpecBuilder<ScreenPoseNode>("screen_pose", "screen")
      .summary(
          "Screen pose (rotation, translation in mm) by PnP from its corners and physical "
          "size.")
      .reference("002_... (ESP32 first-person system), Sec. II-E")
      .input<ScreenQuad>("quad", "the screen corners")
      .output<ScreenPose>("pose", "rvec, tvec (mm), distance, reprojection error")
      .param(&Params::width_mm, "width_mm", "physical width of the screen area (mm)", 1, 1e5)
      .param(&Params::height_mm, "height_mm", "physical height of the screen area (mm)", 1, 1e5)
      .path(&Params::calibration, "calibration",
            "FileStorage with camera_matrix/distortion_coefficients or M1/D1 (\"\" = fx..cy)",
            PathRole::input)
      .param(&Params::fx, "fx", "focal length x (px), without a calibration file", 1, 1e6)
      .param(&Params::fy, "fy", "focal length y (px), without a calibration file", 1, 1e6)
      .param(&Params::cx, "cx", "principal point x (px; < 0 = image centre)", -1, 1e6)
      .param(&Params::cy, "cy", "principal point y (px; < 0 = image centre)", -1, 1e6)
      .parallel()
      .example(
          "- id: pose\n  type: screen_pose\n  inputs: { quad: refined.quad }\n"
          "  params: { width_mm: 344, height_mm: 194, fx: 560, fy: 560 }")
      .build();
}

void ScreenPoseNode::open(const NodeEnv&) {
  if (p_.calibration.empty()) return;
  const calib::CalibrationReader in = calib::CalibrationReader::open(p_.calibration);
  const bool mono = in.has("camera_matrix");
  if (!mono && !in.has("M1"))
    throw RuntimeError("screen_pose: calibration '" + p_.calibration +
                       "' has no camera matrix (camera_matrix or M1)");
  K_ = in.camera_matrix(mono ? "camera_matrix" : "M1", true);
  dist_ = in.distortion(mono ? "distortion_coefficients" : "D1", false);
}

void ScreenPoseNode::process(ProcessContext& ctx) {
  const auto* quad = ctx.get<ScreenQuad>("quad");
  if (!quad) return;
  cv::Mat K = K_, dist = dist_;
  if (K.empty()) {
    const double cx = p_.cx < 0 ? (quad->image_size.width - 1) / 2.0 : p_.cx;
    const double cy = p_.cy < 0 ? (quad->image_size.height - 1) / 2.0 : p_.cy;
    K = (cv::Mat_<double>(3, 3) << p_.fx, 0, cx, 0, p_.fy, cy, 0, 0, 1);
  }
  const float w = static_cast<float>(p_.width_mm), h = static_cast<float>(p_.height_mm);
  const std::vector<cv::Point3f> model{{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}};
  const std::vector<cv::Point2f> img(quad->corners.begin(), quad->corners.end());
  ScreenPose pose;
  if (!cv::solvePnP(model, img, K, dist, pose.rvec, pose.tvec, false, cv::SOLVEPNP_IPPE)) return;
  std::vector<cv::Point2f> back;
  cv::projectPoints(model, pose.rvec, pose.tvec, K, dist, back);
  double err = 0;
  for (size_t i = 0; i < back.size(); ++i) err += cv::norm(back[i] - img[i]);
  pose.reprojection_px = err / 4;
  // The distance to the screen's centre, not its top-left origin.
  cv::Matx33d R;
  cv::Rodrigues(pose.rvec, R);
  const cv::Vec3d centre = R * cv::Vec3d(w / 2.0, h / 2.0, 0) + pose.tvec;
  pose.distance_mm = cv::norm(centre);
  ctx.emit("pose", std::move(pose));
}

HF_REGISTER_NODE(ScreenPoseNode)

}  // namespace hf::nodes
