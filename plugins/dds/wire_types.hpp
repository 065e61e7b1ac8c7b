// The port types dds_subscribe emits for messages that are not images (plugins/dds/README.md):
// a geometry_msgs PoseStamped or PointStamped as received (metres, the publisher's frame_id), and
// a handflow_msgs Packet's JSON value with the type it was sent as. Each has a JSON form, so
// jsonl_writer writes them; a WireJson's is the value as the sender's own type wrote it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/packet.hpp"

namespace hf::dds {

struct RosPose {
  double position[3] = {0, 0, 0};        // metres
  double orientation[4] = {0, 0, 0, 1};  // quaternion x, y, z, w
  std::string frame_id;
};

struct RosPoint {
  double point[3] = {0, 0, 0};  // metres
  std::string frame_id;
};

struct WireJson {
  std::string type;  // the handflow port type it was sent as
  nlohmann::json value;
};

inline void to_json(nlohmann::json& j, const RosPose& p) {
  j = {{"position", {p.position[0], p.position[1], p.position[2]}},
       {"orientation", {p.orientation[0], p.orientation[1], p.orientation[2], p.orientation[3]}},
       {"frame_id", p.frame_id}};
}
inline void to_json(nlohmann::json& j, const RosPoint& p) {
  j = {{"point", {p.point[0], p.point[1], p.point[2]}}, {"frame_id", p.frame_id}};
}
inline void to_json(nlohmann::json& j, const WireJson& w) {
  j = w.value;
}

}  // namespace hf::dds

HF_DECLARE_TYPE(hf::dds::RosPose, "RosPoseStamped")
HF_DECLARE_TYPE(hf::dds::RosPoint, "RosPointStamped")
HF_DECLARE_TYPE(hf::dds::WireJson, "WireJson")
