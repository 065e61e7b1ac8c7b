#include "nodes/stereo/stereo_types.hpp"

namespace hf {

namespace {
nlohmann::json pt(const cv::Point2d& p) {
  return {p.x, p.y};
}
nlohmann::json pt(const cv::Point3d& p) {
  return {p.x, p.y, p.z};
}
}  // namespace

void to_json(nlohmann::json& j, const HandContour& c) {
  j = {{"points", c.points.size()},
       {"perimeter", c.perimeter},
       {"area", c.area},
       {"finger_defects", c.finger_defects}};
}

void to_json(nlohmann::json& j, const HandFeatures2D& f) {
  nlohmann::json tips = nlohmann::json::array(), defects = nlohmann::json::array();
  for (const auto& t : f.tips) tips.push_back(pt(cv::Point2d(t)));
  for (const auto& d : f.defects) defects.push_back(pt(cv::Point2d(d)));
  j = {{"tips", tips},
       {"defects", defects},
       {"palm", pt(cv::Point2d(f.palm))},
       {"palm_radius", f.palm_radius},
       {"thumb", f.thumb},
       {"middle", f.middle}};
}

void to_json(nlohmann::json& j, const HandFeatures3D& f) {
  j = {{"palm", pt(f.palm)}, {"middle", pt(f.middle)}, {"thumb", pt(f.thumb)}};
}

void to_json(nlohmann::json& j, const HandFramePose& p) {
  nlohmann::json r = nlohmann::json::array(), cube = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) r.push_back({p.R(i, 0), p.R(i, 1), p.R(i, 2)});
  for (const auto& c : p.cube2d) cube.push_back(pt(c));
  j = {{"R", r},
       {"t", {p.t[0], p.t[1], p.t[2]}},
       {"angles_deg", {{"phi", p.phi}, {"theta", p.theta}, {"varphi", p.varphi}}},
       {"eq3_residual", p.eq3_residual},
       {"palm_middle_mm", p.palm_middle_mm},
       {"cube2d", cube}};
}

}  // namespace hf
