#include "nodes/screen/screen_types.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace hf {

namespace {
nlohmann::json segs(const std::vector<cv::Vec4f>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& l : v) a.push_back({l[0], l[1], l[2], l[3]});
  return a;
}
double dist(cv::Point2f a, cv::Point2f b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
}  // namespace

bool ScreenQuad::contains(cv::Point2f p) const {
  const std::vector<cv::Point2f> poly(corners.begin(), corners.end());
  return cv::pointPolygonTest(poly, p, false) >= 0;
}
double ScreenQuad::width() const {
  return 0.5 * (dist(corners[0], corners[1]) + dist(corners[3], corners[2]));
}
double ScreenQuad::height() const {
  return 0.5 * (dist(corners[0], corners[3]) + dist(corners[1], corners[2]));
}
cv::Rect ScreenQuad::bounds() const {
  const std::vector<cv::Point2f> poly(corners.begin(), corners.end());
  return cv::boundingRect(poly);
}
cv::Rect ScreenQuad::search_box(double margin_frac, cv::Size size) const {
  const cv::Rect b = bounds();
  const int mx = cvRound(b.width * margin_frac), my = cvRound(b.height * margin_frac);
  return cv::Rect(b.x - mx, b.y - my, b.width + 2 * mx, b.height + 2 * my) & cv::Rect({0, 0}, size);
}

void to_json(nlohmann::json& j, const LineSegments& l) {
  j = {{"lines", segs(l.lines)}, {"width", l.image_size.width}, {"height", l.image_size.height}};
}
void to_json(nlohmann::json& j, const OrientedLines& l) {
  j = {
      {"horizontal", segs(l.horizontal)}, {"vertical", segs(l.vertical)}, {"extended", l.extended}};
}
void to_json(nlohmann::json& j, const LineIntersections& l) {
  nlohmann::json pts = nlohmann::json::array();
  for (size_t i = 0; i < l.points.size(); ++i)
    if (l.inside[i]) pts.push_back({l.points[i].x, l.points[i].y});
  j = {{"horizontal", l.horizontal}, {"vertical", l.vertical}, {"points", pts}};
}
void to_json(nlohmann::json& j, const ScreenQuad& q) {
  nlohmann::json c = nlohmann::json::array();
  for (const auto& p : q.corners) c.push_back({p.x, p.y});
  j = {{"corners", c}, {"score", q.score}};
}
void to_json(nlohmann::json& j, const ScreenPose& p) {
  j = {{"rvec", {p.rvec[0], p.rvec[1], p.rvec[2]}},
       {"tvec_mm", {p.tvec[0], p.tvec[1], p.tvec[2]}},
       {"distance_mm", p.distance_mm},
       {"reprojection_px", p.reprojection_px}};
}

bool intersect_lines(const cv::Vec4f& a, const cv::Vec4f& b, cv::Point2f& out) {
  // Solve [d_a  -d_b] [t u]^T = p_b - p_a for the crossing of the two parametric lines.
  const double dax = a[2] - a[0], day = a[3] - a[1];
  const double dbx = b[2] - b[0], dby = b[3] - b[1];
  const double det = dax * (-dby) - day * (-dbx);
  const double scale = std::hypot(dax, day) * std::hypot(dbx, dby);
  if (scale <= 0 || std::abs(det) < 1e-6 * scale) return false;
  const double rx = b[0] - a[0], ry = b[1] - a[1];
  const double t = (rx * (-dby) - ry * (-dbx)) / det;
  out = {static_cast<float>(a[0] + t * dax), static_cast<float>(a[1] + t * day)};
  return true;
}

double quad_area(const std::array<cv::Point2f, 4>& q) {
  double a = 0;
  for (int i = 0; i < 4; ++i) a += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
  return std::abs(a) / 2;
}

bool plausible_quad(const std::array<cv::Point2f, 4>& q, double min_side_px) {
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f a = q[i], b = q[(i + 1) % 4], c = q[(i + 2) % 4];
    if (dist(a, b) < min_side_px) return false;
    // Clockwise on screen (y down) means a positive cross product at every vertex.
    const double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
    if (cross <= 0) return false;
  }
  return q[0].x < q[1].x && q[3].x < q[2].x && q[0].y < q[3].y && q[1].y < q[2].y;
}

}  // namespace hf
