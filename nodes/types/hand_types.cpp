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

}  // namespace hf
