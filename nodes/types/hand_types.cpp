#include "nodes/types/hand_types.hpp"

namespace hf {

void to_json(nlohmann::json& j, const Fingertip& f) {
  j = {{"x", f.point.x}, {"y", f.point.y}, {"confidence", f.confidence}, {"finger", f.finger}};
}

void to_json(nlohmann::json& j, const HandLandmarks& h) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : h.points) pts.push_back({p.x, p.y, p.z});
  j = {{"points", pts}, {"presence", h.presence}, {"handedness", h.handedness}};
}

void to_json(nlohmann::json& j, const HandLandmarksList& h) {
  j = nlohmann::json::array();
  for (const HandLandmarks& x : h.hands) j.push_back(x);
}

void to_json(nlohmann::json& j, const HandBoxes& b) {
  j = nlohmann::json::array();
  for (const cv::Rect& r : b.boxes) j.push_back({r.x, r.y, r.width, r.height});
}

void to_json(nlohmann::json& j, const FingerCounts& c) {
  static constexpr const char* kNames[5] = {"thumb", "index", "middle", "ring", "little"};
  j = nlohmann::json::array();
  for (const FingerCount& h : c.hands) {
    nlohmann::json fingers = nlohmann::json::array();
    for (int k = 0; k < 5; ++k)
      if (h.extended[k]) fingers.push_back(kNames[k]);
    j.push_back({{"box", {h.box.x, h.box.y, h.box.width, h.box.height}},
                 {"count", h.count},
                 {"fingers", fingers}});
  }
}

}  // namespace hf
