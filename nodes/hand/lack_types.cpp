#include "nodes/hand/lack_types.hpp"

namespace hf::lack {
namespace {

nlohmann::json pt(cv::Point2f p) {
  return {p.x, p.y};
}
nlohmann::json pt(cv::Point3f p) {
  return {p.x, p.y, p.z};
}

nlohmann::json finger_json(const NumberedFinger& f) {
  if (!f.visible) return {{"visible", false}};
  return {{"visible", true},
          {"tip", pt(f.tip)},
          {"joint", pt(f.joint)},
          {"centroid", pt(f.centroid)},
          {"tip_depth_mm", f.tip_depth_mm}};
}

}  // namespace

void to_json(nlohmann::json& j, const HandSeed& v) {
  j = {{"point", pt(v.point)}, {"depth_mm", v.depth_mm}, {"tracked", v.tracked}};
}

void to_json(nlohmann::json& j, const HandSegment& v) {
  j = {{"seed", pt(v.seed)},
       {"radius_px", v.radius_px},
       {"depth_mm", v.depth_mm},
       {"pixels", v.mask.empty() ? 0 : cv::countNonZero(v.mask)}};
}

void to_json(nlohmann::json& j, const PalmCircle& v) {
  j = {{"center", pt(v.center)}, {"radius", v.radius}, {"depth_mm", v.depth_mm}};
}

void to_json(nlohmann::json& j, const FingertipSet& v) {
  j = nlohmann::json::array();
  for (size_t i = 0; i < v.tips.size(); ++i)
    j.push_back({{"tip", pt(v.tips[i])}, {"depth_mm", v.depth_mm[i]}});
}

void to_json(nlohmann::json& j, const FingerClusters& v) {
  nlohmann::json c = nlohmann::json::array();
  for (const auto& k : v.clusters) c.push_back({{"tip", pt(k.tip)}, {"pixels", k.points.size()}});
  j = {{"clusters", c}, {"noise_points", v.noise_points}};
}

void to_json(nlohmann::json& j, const BaseJoints& v) {
  j = nlohmann::json::array();
  for (const auto& f : v.fingers)
    j.push_back({{"tip", pt(f.tip)},
                 {"centroid", pt(f.centroid)},
                 {"axis", pt(f.axis)},
                 {"joint", pt(f.joint)},
                 {"pixels", f.pixels}});
}

void to_json(nlohmann::json& j, const NumberedFingers& v) {
  nlohmann::json f = nlohmann::json::object();
  for (int i = 0; i < kFingers; ++i) f[hf::synth::kFingerNames[i]] = finger_json(v.finger[i]);
  j = {{"initialised", v.initialised}, {"palm", v.palm}, {"fingers", f}};
}

void to_json(nlohmann::json& j, const HandPoseEstimate& v) {
  nlohmann::json f = nlohmann::json::object();
  for (int i = 0; i < kFingers; ++i) {
    nlohmann::json e = finger_json(v.finger[i]);
    if (v.finger[i].visible) {
      e["tip3d"] = pt(v.tip3d[i]);
      e["joint3d"] = pt(v.joint3d[i]);
    }
    f[hf::synth::kFingerNames[i]] = e;
  }
  j = {{"palm", v.palm}, {"palm3d", pt(v.palm3d)}, {"fingers", f}, {"angles", v.angles}};
}

}  // namespace hf::lack
