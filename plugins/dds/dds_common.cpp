// plugins/dds: the shared participant, QoS, stamps and the type guard (dds_common.hpp).
#include "plugins/dds/dds_common.hpp"

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>

namespace hf::dds {

Kind parse_kind(const std::string& m) {
  if (m == "image") return Kind::image;
  if (m == "compressed") return Kind::compressed;
  if (m == "pose") return Kind::pose;
  if (m == "point") return Kind::point;
  if (m == "json") return Kind::json;
  throw RuntimeError("unknown message kind '" + m + "'");
}

const char* ros_type(Kind k) {
  switch (k) {
    case Kind::image:
      return "sensor_msgs/msg/Image";
    case Kind::compressed:
      return "sensor_msgs/msg/CompressedImage";
    case Kind::pose:
      return "geometry_msgs/msg/PoseStamped";
    case Kind::point:
      return "geometry_msgs/msg/PointStamped";
    case Kind::json:
      return "handflow_msgs/msg/Packet";
  }
  return "";
}

const dds_topic_descriptor_t* descriptor(Kind k) {
  switch (k) {
    case Kind::image:
      return &sensor_msgs_msg_dds__Image__desc;
    case Kind::compressed:
      return &sensor_msgs_msg_dds__CompressedImage__desc;
    case Kind::pose:
      return &geometry_msgs_msg_dds__PoseStamped__desc;
    case Kind::point:
      return &geometry_msgs_msg_dds__PointStamped__desc;
    case Kind::json:
      return &handflow_msgs_msg_dds__Packet__desc;
  }
  return nullptr;
}

uint32_t resolve_domain(int64_t param, const std::string& node_id) {
  if (param >= 0) return static_cast<uint32_t>(param);
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(env, &end, 10);
  if (errno != 0 || *end != '\0' || v < 0 || v > 232)
    throw RuntimeError("node '" + node_id + "': parameter 'domain' is -1 (from ROS_DOMAIN_ID), " +
                       "but ROS_DOMAIN_ID='" + env + "' is not a domain id in [0, 232]");
  return static_cast<uint32_t>(v);
}

std::string wire_topic(const std::string& topic) {
  return "rt/" + (topic.starts_with('/') ? topic.substr(1) : topic);
}

std::string topic_issue(const std::string& topic) {
  const std::string t = topic.starts_with('/') ? topic.substr(1) : topic;
  if (t.empty()) return "is empty (a ROS 2 topic name such as hand/left_image is needed)";
  if (t.back() == '/' || t.find("//") != std::string::npos)
    return "'" + topic + "' has an empty name part (a trailing or doubled '/')";
  for (char c : t)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/'))
      return "'" + topic + "' has the character '" + std::string(1, c) +
             "': ROS 2 topic names take letters, digits, '_' and '/'";
  if (std::isdigit(static_cast<unsigned char>(t[0])))
    return "'" + topic + "' starts with a digit, which ROS 2 topic names may not";
  return "";
}

QosChoice parse_qos(const std::string& reliability, int64_t depth) {
  return {reliability != "best_effort", static_cast<int>(depth)};
}

Entity& Entity::operator=(Entity&& o) noexcept {
  if (this != &o) {
    reset();
    e_ = o.e_;
    o.e_ = 0;
  }
  return *this;
}

void Entity::reset() {
  if (e_ > 0) dds_delete(e_);
  e_ = 0;
}

dds_return_t check_rc(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw RuntimeError(what + ": " + dds_strretcode(rc));
  return rc;
}

std::shared_ptr<Entity> participant(uint32_t domain) {
  static std::mutex mu;
  static std::map<uint32_t, std::weak_ptr<Entity>> live;
  std::lock_guard lock(mu);
  if (auto p = live[domain].lock()) return p;
  const dds_entity_t e = dds_create_participant(domain, nullptr, nullptr);
  if (e < 0)
    throw RuntimeError("cannot join DDS domain " + std::to_string(domain) + ": " +
                       dds_strretcode(e) +
                       " (check CYCLONEDDS_URI; plugins/dds/README.md has a loopback example)");
  auto p = std::make_shared<Entity>(e);
  live[domain] = p;
  return p;
}

int64_t wall_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
}

int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void fill_header(std_msgs_msg_dds__Header_& h, const Timestamp& ts, const std::string& frame_id) {
  // capture_ns is on the steady clock: move it onto the wall clock by its age now.
  const int64_t wall = wall_now_ns() - (steady_now_ns() - ts.capture_ns);
  h.stamp.sec = static_cast<int32_t>(wall / 1'000'000'000);
  h.stamp.nanosec = static_cast<uint32_t>(wall % 1'000'000'000);
  // %.17g: the media time's double exactly (filters downstream integrate over it).
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "|hf:%lld:%.17g", static_cast<long long>(ts.frame),
                ts.media_time_s);
  h.frame_id = dds_string_dup((frame_id + stamp).c_str());
}

void free_header(std_msgs_msg_dds__Header_& h) {
  dds_string_free(h.frame_id);
  h.frame_id = nullptr;
}

Stamp read_header(const std_msgs_msg_dds__Header_& h) {
  Stamp s;
  s.wall_ns = int64_t{h.stamp.sec} * 1'000'000'000 + h.stamp.nanosec;
  const std::string id = h.frame_id ? h.frame_id : "";
  const size_t at = id.rfind("|hf:");
  s.frame_id = id.substr(0, at);
  if (at == std::string::npos) return s;
  long long frame = -1;
  double media = 0;
  if (std::sscanf(id.c_str() + at, "|hf:%lld:%lf", &frame, &media) == 2 && frame >= 0) {
    s.frame = frame;
    s.media_s = media;
  }
  return s;
}

TypeGuard::TypeGuard(dds_entity_t participant, dds_entity_t remote_kind, std::string wire_topic,
                     std::string type_name)
    : topic_(std::move(wire_topic)), type_(std::move(type_name)) {
  reader_ = Entity(check_rc(dds_create_reader(participant, remote_kind, nullptr, nullptr),
                            "cannot read DDS discovery data"));
}

std::optional<std::string> TypeGuard::mismatch() {
  void* samples[16] = {};
  dds_sample_info_t infos[16];
  std::optional<std::string>& found = found_;
  for (;;) {
    const dds_return_t n = dds_take(reader_.get(), samples, infos, 16, 16);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (!found && ep->topic_name && topic_ == ep->topic_name && ep->type_name &&
          type_ != ep->type_name)
        found = "topic '" + topic_ + "' already carries " + ep->type_name +
                " from another endpoint, and this node uses " + type_ +
                ": one topic, one type (set the same `message` on both sides, or another topic)";
    }
    dds_return_loan(reader_.get(), samples, n);
  }
  return found;
}

Entity create_topic(dds_entity_t pp, Kind k, const std::string& wire, const std::string& what) {
  const dds_entity_t t = dds_create_topic(pp, descriptor(k), wire.c_str(), nullptr, nullptr);
  if (t < 0)
    throw RuntimeError(what + ": cannot create the topic as " + descriptor(k)->m_typename + " (" +
                       dds_strretcode(t) +
                       "; another node of this process may use the topic with another type)");
  return Entity(t);
}

dds_qos_t* endpoint_qos(const QosChoice& q) {
  dds_qos_t* qos = dds_create_qos();
  if (q.reliable) {
    // KEEP_ALL bounded to `depth` unacknowledged samples: a full reader refuses samples and the
    // writer waits. With KEEP_LAST, Cyclone 0.10 lets a new sample push an unacknowledged one
    // out when a reader falls behind (measured: 263 of 600 frames lost by dds_hop_bench).
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_resource_limits(qos, q.depth, DDS_LENGTH_UNLIMITED, q.depth);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  }
  return qos;
}

}  // namespace hf::dds
