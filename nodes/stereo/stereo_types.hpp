// Port types of the stereo AR system (Ng, Tan, Wong, 000_..., Sec. III): the hand contour of one
// view, its 2D features (Sec. III-C), the three triangulated points (eq. (2)) and the hand frame
// pose with the projected cube and axes (Sec. III-D, eq. (3)).
//
// 3D points are in the rectified left camera frame (what Q of eq. (2) reconstructs), millimetres.
#pragma once

#include <array>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "core/packet.hpp"

namespace hf {

// The hand candidate of one view (Sec. III-B): the chosen outer contour.
struct HandContour {
  std::vector<cv::Point> points;
  double perimeter = 0, area = 0;
  int finger_defects = 0;  // defects deeper than the defect threshold (how it was picked)
  cv::Size image_size;
  std::vector<int> hull;  // convex hull of `points` (indices, ascending), as convexity() gives it
                          // (empty = not computed; consumers then compute it)
};

// The window a hand found in the previous frame leaves for this one (the `track` inputs of
// stereo_rectify, skin_mask and hand_contour, fed by hand_contour's contour@prev): the contour's
// bounding box grown by margin_px on each side, clipped to the image. Empty (= the whole image)
// when there is no contour, it comes from an image of another size or margin_px < 0.
cv::Rect track_window(const HandContour* c, int margin_px, cv::Size image);
// Sets every pixel of m outside r to 0 (r inside m), without touching r.
void zero_outside(cv::Mat& m, const cv::Rect& r);

// The output images of a node that writes only a window of them (stereo_rectify and skin_mask
// with `track`; 0 outside), kept from frame to frame. get() hands out an image of that size and
// type that is 0 outside `window`; the window's pixels are left for the caller to write, all of
// them. A buffer no packet holds any more (its cv::Mat reference count is back to this pool's
// own) is reused, and only the part of its last window that the new window leaves is cleared:
// the windows of successive frames mostly overlap, so this replaces clearing (and allocating)
// the whole image every frame. Otherwise (every buffer still in use downstream) a new one is
// made, and kept while fewer than kBuffers are. Thread-safe: parallel nodes call it from several
// frames at once.
class WindowBuffers {
 public:
  cv::Mat get(cv::Size size, int type, const cv::Rect& window);

 private:
  static constexpr size_t kBuffers = 4;
  struct Buffer {
    cv::Mat mat;
    cv::Rect window;  // where it may be non-zero
  };
  std::mutex mu_;
  std::vector<Buffer> buffers_;
};

// Sec. III-C features of one view. thumb/middle index into `tips` (-1 = not labelled).
struct HandFeatures2D {
  std::vector<cv::Point2f> tips;   // fingertips, in hull order
  std::vector<cv::Point> defects;  // farthest points of the deep convexity defects
  cv::Point2f palm;                // palm centre (distance-transform maximum in the box)
  float palm_radius = 0;           // the distance-transform value there
  cv::Rect palm_box;               // the box spanned by the convexity points
  int thumb = -1, middle = -1;
  bool labelled() const { return thumb >= 0 && middle >= 0; }
};

// The three points of Sec. III-D reconstructed by eq. (2).
struct HandFeatures3D {
  cv::Point3d palm, middle, thumb;
  double disparity_palm = 0, disparity_middle = 0, disparity_thumb = 0;
};

// The hand coordinate system in the camera frame (Sec. III-D): X_cam = R X_hand + t; R's columns
// are the hand axes x (towards the middle tip), y = z x x, z = OX x OA. `phi`, `theta`, `varphi`
// are the angles of the paper's steps 3, 5, 7 (degrees); `eq3_residual` is the largest element of
// |(Rz Ry Rx)^T - R|, which must be ~0.
struct HandFramePose {
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t{0, 0, 0};
  double phi = 0, theta = 0, varphi = 0;
  double eq3_residual = 0;
  std::array<cv::Point2d, 8> cube2d{};  // rectified left image: bottom face 0-3, top face 4-7
  std::array<cv::Point2d, 4> axes2d{};  // origin, x end, y end, -z end (the cube side)
  double palm_middle_mm = 0;
};

void to_json(nlohmann::json& j, const HandContour& c);
void to_json(nlohmann::json& j, const HandFeatures2D& f);
void to_json(nlohmann::json& j, const HandFeatures3D& f);
void to_json(nlohmann::json& j, const HandFramePose& p);

}  // namespace hf

HF_DECLARE_TYPE(hf::HandContour, "HandContour")
HF_DECLARE_TYPE(hf::HandFeatures2D, "HandFeatures2D")
HF_DECLARE_TYPE(hf::HandFeatures3D, "HandFeatures3D")
HF_DECLARE_TYPE(hf::HandFramePose, "HandFramePose")
