#include "nodes/fingertip/pointing_fingertip.hpp"

#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec PointingFingertip::spec() {
  return SpecBuilder<PointingFingertip>("pointing_fingertip", "fingertip")
      .summary(
          "Index fingertip of a pointing hand: the hull vertex farthest from where the hand "
          "enters the view, inside the region.")
      .reference("002_... (ESP32 first-person system), Sec. II-F")
      .input<HandContour>("contour", "the hand (or finger) contour")
      .optional_input<ScreenQuad>("region", "the region of interest the tip must lie in")
      .output<Fingertip>("tip", "the index fingertip; empty = none")
      .param(&Params::border_px, "border_px",
             "contour points this close to the image or region border are the hand's entry (px)", 0,
             100)
      .param(&Params::min_length_px, "min_length_px",
             "the tip must be at least this far from the base (px)", 0, 10000)
      .param(&Params::cap_arc_px, "cap_arc_px",
             "> 0: the tip is the midpoint of the contour points this far (arc length, px) on "
             "either side of the extreme vertex, the centre of the fingertip's pad; 0: the vertex",
             0, 1000)
      .parallel()
      .example(
          "- id: tip_raw\n  type: pointing_fingertip\n"
          "  inputs: { contour: hand.contour, region: roi.region }\n  params: { border_px: 4 }")
      .build();
}

namespace {

double segment_distance(cv::Point2f p, cv::Point2f a, cv::Point2f b) {
  const cv::Point2f ab = b - a;
  const float len2 = ab.dot(ab);
  const float t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.f, 1.f) : 0.f;
  return cv::norm(p - (a + t * ab));
}

}  // namespace

cv::Point2f cap_centre(const std::vector<cv::Point>& contour, int vertex, double arc_px) {
  const int n = static_cast<int>(contour.size());
  auto walk = [&](int step) {
    double s = 0;
    int j = vertex;
    for (int k = 0; k < n - 1 && s < arc_px; ++k) {
      const int next = (j + step + n) % n;
      s += cv::norm(contour[static_cast<size_t>(next)] - contour[static_cast<size_t>(j)]);
      j = next;
    }
    return cv::Point2f(contour[static_cast<size_t>(j)]);
  };
  return (walk(1) + walk(-1)) * 0.5f;
}

void PointingFingertip::process(ProcessContext& ctx) {
  const auto* contour = ctx.get<HandContour>("contour");
  if (!contour || contour->points.size() < 3) return;
  const auto* region = ctx.get<ScreenQuad>("region");
  const cv::Size size = contour->image_size;
  auto on_boundary = [&](cv::Point2f p) {
    if (p.x < p_.border_px || p.y < p_.border_px || p.x > size.width - 1 - p_.border_px ||
        p.y > size.height - 1 - p_.border_px)
      return true;
    if (!region) return false;
    for (int i = 0; i < 4; ++i)
      if (segment_distance(p, region->corners[i], region->corners[(i + 1) % 4]) <
          p_.border_px + 2)  // region_mask insets the polygon by a couple of pixels
        return true;
    return false;
  };
  cv::Point2f base(0, 0);
  int n_base = 0;
  for (const auto& p : contour->points)
    if (on_boundary(p)) base += cv::Point2f(p), ++n_base;
  if (n_base > 0) {
    base *= 1.0f / n_base;
  } else {
    const cv::Rect box = cv::boundingRect(contour->points);
    cv::Mat fill = cv::Mat::zeros(box.height + 2, box.width + 2, CV_8UC1);
    std::vector<std::vector<cv::Point>> shifted{contour->points};
    for (auto& p : shifted[0]) p -= box.tl() - cv::Point(1, 1);
    cv::drawContours(fill, shifted, 0, cv::Scalar(255), cv::FILLED);
    cv::Mat dist;
    cv::distanceTransform(fill, dist, cv::DIST_L2, 3);
    cv::Point at;
    cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &at);
    base = cv::Point2f(at + box.tl() - cv::Point(1, 1));
  }
  std::vector<int> hull;
  cv::convexHull(contour->points, hull, false, false);
  double best = p_.min_length_px;
  int tip_index = -1;
  for (int i : hull) {
    const cv::Point2f p = contour->points[static_cast<size_t>(i)];
    if (on_boundary(p)) continue;
    const double d = cv::norm(p - base);
    if (d > best) best = d, tip_index = i;
  }
  if (tip_index < 0) return;
  cv::Point2f tip = contour->points[static_cast<size_t>(tip_index)];
  if (p_.cap_arc_px > 0) tip = cap_centre(contour->points, tip_index, p_.cap_arc_px);
  if (region && !region->contains(tip)) return;
  ctx.emit("tip", Fingertip{tip, 1.0f, 1});
}

HF_REGISTER_NODE(PointingFingertip)

}  // namespace hf::nodes
