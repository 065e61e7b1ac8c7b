#include "nodes/hand/lack_types.hpp"

#include <atomic>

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

cv::Rect mask_roi(const HandSegment& seg) {
  const cv::Rect all(0, 0, seg.mask.cols, seg.mask.rows);
  return seg.roi.empty() ? all : (seg.roi & all);
}

cv::Mat MaskPool::zeros(cv::Size size, cv::Rect write) {
  write &= cv::Rect(cv::Point(0, 0), size);
  std::lock_guard lock(mu_);
  for (Buffer& b : buffers_) {
    // 1: only the pool holds it; every packet and header that shared it has been released (the
    // count is changed atomically by OpenCV; acquire pairs with its release of the last user).
    if (std::atomic_ref<int>(b.mat.u->refcount).load(std::memory_order_acquire) != 1) continue;
    if (b.mat.size() != size)
      b.mat = cv::Mat::zeros(size, CV_8UC1);
    else if (!b.dirty.empty())
      b.mat(b.dirty).setTo(cv::Scalar(0));
    b.dirty = write;
    return b.mat;
  }
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  if (buffers_.size() < kCapacity) buffers_.push_back({m, write});
  return m;
}

void to_json(nlohmann::json& j, const HandSeed& v) {
  j = {{"point", pt(v.point)}, {"depth_mm", v.depth_mm}, {"tracked", v.tracked}};
}

void to_json(nlohmann::json& j, const HandSegment& v) {
  j = {{"seed", pt(v.seed)},
       {"radius_px", v.radius_px},
       {"depth_mm", v.depth_mm},
       {"pixels", v.mask.empty() ? 0 : cv::countNonZero(v.mask(mask_roi(v)))}};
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
