// dds_publish (dds_publish.hpp, plugins/dds/README.md).
#include "plugins/dds/dds_publish.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "core/mat.hpp"
#include "nodes/stereo/stereo_types.hpp"

namespace hf::dds {

namespace {

// sensor_msgs/image_encodings names of the Mats handflow's nodes produce.
const char* ros_encoding(int cv_type) {
  switch (cv_type) {
    case CV_8UC1:
      return "mono8";
    case CV_8UC3:
      return "bgr8";
    case CV_8UC4:
      return "bgra8";
    case CV_16UC1:
      return "16UC1";
    case CV_16SC1:
      return "16SC1";
    case CV_32FC1:
      return "32FC1";
    default:
      return nullptr;
  }
}

std::optional<ParamIssue> check_params(const PublishParams& p) {
  if (auto why = topic_issue(p.topic); !why.empty()) return ParamIssue{"topic", why};
  if (p.message == "compressed" && p.format == "jpeg" && p.quality < 1)
    return ParamIssue{"quality", "must be in [1, 100] for JPEG"};
  return std::nullopt;
}

}  // namespace

NodeSpec DdsPublish::spec() {
  return SpecBuilder<DdsPublish>("dds_publish", "io")
      .summary(
          "Publishes its input on a DDS topic (Cyclone DDS) as a ROS 2 message: a Mat as "
          "sensor_msgs/msg/Image or CompressedImage (JPEG/PNG), a HandFramePose as "
          "geometry_msgs/msg/PoseStamped, a HandFeatures3D's palm as PointStamped, any type with "
          "a JSON form as handflow_msgs/msg/Packet. The topic on the wire is rt/<topic>; the "
          "header carries the frame index, media and capture time; reliable QoS applies "
          "backpressure, best effort drops. The end of the stream disposes the topic "
          "(subscribers end). plugins/dds/README.md")
      .reference("plugins/dds/README.md; ROS 2 rosidl_generator_dds_idl type names")
      .input<AnyType>("in", "the value to publish (empty packets are not sent)")
      .param(&Params::topic, "topic", "ROS 2 topic name, without the rt/ prefix")
      .param(&Params::domain, "domain", "DDS domain id; -1 = ROS_DOMAIN_ID (0 when unset)", -1, 232)
      .choice(&Params::message, "message",
              "ROS 2 message: image (sensor_msgs/Image, raw), compressed "
              "(sensor_msgs/CompressedImage), pose (geometry_msgs/PoseStamped, from a "
              "HandFramePose), point (geometry_msgs/PointStamped, a HandFeatures3D's palm), json "
              "(handflow_msgs/Packet, any type with a JSON form)",
              {"image", "compressed", "pose", "point", "json"})
      .choice(&Params::format, "format", "message: compressed: the codec", {"jpeg", "png"})
      .param(&Params::quality, "quality", "JPEG quality (PNG: compression level 0-9 = quality/10)",
             0, 100)
      .choice(&Params::reliability, "reliability",
              "reliable (backpressure, nothing lost: the split of an `overflow: block` edge) or "
              "best_effort (a slow subscriber loses frames: a `drop_oldest` edge)",
              {"reliable", "best_effort"})
      .param(&Params::depth, "depth",
             "samples the writer keeps for late acknowledgement (the edge's capacity)", 1, 10000)
      .param(&Params::frame_id, "frame_id", "std_msgs/Header frame_id (before the handflow stamp)")
      .param(&Params::wait_for_subscribers, "wait_for_subscribers",
             "before the first frame, wait until this many subscribers have matched", 0, 1000)
      .param(&Params::wait_s, "wait_s",
             "how long to wait for them (s; 0 = no limit); then an error naming the topic", 0,
             86400)
      .check(check_params)
      .example(
          "- id: pub_left\n  type: dds_publish\n  inputs: { in: camera.left }\n  params: { topic: "
          "ng2014/left, message: image }")
      .build();
}

void DdsPublish::open(const NodeEnv& env) {
  id_ = env.node_id;
  wire_ = wire_topic(p_.topic);
  const uint32_t domain = resolve_domain(p_.domain, id_);
  participant_ = participant(domain);
  const dds_entity_t pp = participant_->get();
  const std::string what = "node '" + id_ + "': topic '" + wire_ + "'";
  topic_ = create_topic(pp, kind_, wire_, what);
  // A reliable write blocks at most 100 ms per try, so a stop (Ctrl-C, an error) is seen.
  dds_qos_t* qos = endpoint_qos(parse_qos(p_.reliability, p_.depth));
  const dds_entity_t w = dds_create_writer(pp, topic_.get(), qos, nullptr);
  dds_delete_qos(qos);
  writer_ = Entity(check_rc(w, what + ": cannot create the writer"));
  guard_ = std::make_unique<TypeGuard>(pp, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, wire_,
                                       descriptor(kind_)->m_typename);
}

void DdsPublish::check_type_guard() {
  if (auto m = guard_->mismatch()) throw RuntimeError(*m);
}

void DdsPublish::wait_for_readers(ProcessContext& ctx) {
  waited_ = true;
  if (p_.wait_for_subscribers == 0) return;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    check_type_guard();
    dds_publication_matched_status_t st{};
    check_rc(dds_get_publication_matched_status(writer_.get(), &st), "matched status");
    if (st.current_count >= p_.wait_for_subscribers) return;
    if (p_.wait_s > 0 &&
        std::chrono::steady_clock::now() - start > std::chrono::duration<double>(p_.wait_s))
      throw RuntimeError("topic '" + wire_ + "': " + std::to_string(st.current_count) + " of " +
                         std::to_string(p_.wait_for_subscribers) +
                         " subscribers matched within wait_s " + std::to_string(p_.wait_s) +
                         " s (is the subscribing graph running, on the same domain?)");
    if (!ctx.wait_until(std::chrono::steady_clock::now() + std::chrono::milliseconds(20))) {
      if (ctx.stopping()) return;
    }
  }
}

void DdsPublish::write(const void* sample, ProcessContext& ctx) {
  const int64_t t0 = steady_now_ns();
  for (;;) {
    const dds_return_t rc = dds_write(writer_.get(), sample);
    if (rc == DDS_RETCODE_OK) break;
    if (rc != DDS_RETCODE_TIMEOUT) check_rc(rc, "topic '" + wire_ + "': write failed");
    // A reliable subscriber is still full after max_blocking_time: wait on, unless the run stops.
    if (ctx.stopping()) return;
    check_type_guard();
  }
  // A write that took over 1 ms waited for a full subscriber (backpressure): serializing even a
  // 640x480 BGR frame takes ~0.3 ms.
  const int64_t took = steady_now_ns() - t0;
  if (took > 1'000'000) {
    ++blocked_;
    blocked_ns_ += took;
  }
  ++sent_;
}

void DdsPublish::process(ProcessContext& ctx) {
  if (!waited_) wait_for_readers(ctx);
  const Packet& in = ctx.input("in");
  if (in.empty()) return;
  if ((sent_ & 63) == 0) check_type_guard();
  switch (kind_) {
    case Kind::image:
      return write_image(in, ctx);
    case Kind::compressed:
      return write_compressed(in, ctx);
    case Kind::pose:
      return write_pose(in, ctx);
    case Kind::point:
      return write_point(in, ctx);
    case Kind::json:
      return write_json(in, ctx);
  }
}

void DdsPublish::write_image(const Packet& in, ProcessContext& ctx) {
  const cv::Mat& m = require_mat(ctx, "in");
  const char* enc = ros_encoding(m.type());
  if (!enc)
    throw RuntimeError("input 'in': a " + describe_mat(m) +
                       " image has no sensor_msgs/Image encoding (mono8, bgr8, bgra8, 16UC1, "
                       "16SC1, 32FC1)");
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  sensor_msgs_msg_dds__Image_ msg{};
  fill_header(msg.header, in.timestamp(), p_.frame_id);
  msg.height = static_cast<uint32_t>(c.rows);
  msg.width = static_cast<uint32_t>(c.cols);
  msg.encoding = const_cast<char*>(enc);
  msg.is_bigendian = 0;
  msg.step = static_cast<uint32_t>(c.step[0]);
  msg.data._buffer = c.data;
  msg.data._length = msg.data._maximum = static_cast<uint32_t>(c.total() * c.elemSize());
  msg.data._release = false;
  write(&msg, ctx);
  free_header(msg.header);
}

void DdsPublish::write_compressed(const Packet& in, ProcessContext& ctx) {
  const cv::Mat& m = require_mat(ctx, "in");
  const char* enc = ros_encoding(m.type());
  const bool jpeg = p_.format == "jpeg";
  if (jpeg ? (m.type() != CV_8UC1 && m.type() != CV_8UC3)
           : (m.type() != CV_8UC1 && m.type() != CV_8UC3 && m.type() != CV_16UC1))
    throw RuntimeError("input 'in': " + p_.format + " cannot hold a " + describe_mat(m) +
                       " image (JPEG: 8UC1, 8UC3; PNG: also 16UC1)");
  std::vector<uchar> bytes;
  const std::vector<int> opts =
      jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, static_cast<int>(p_.quality)}
           : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION,
                              std::min(9, static_cast<int>(p_.quality / 10))};
  if (!cv::imencode(jpeg ? ".jpg" : ".png", m, bytes, opts))
    throw RuntimeError("input 'in': cannot encode a " + describe_mat(m) + " image as " + p_.format);
  // image_transport's compressed format string: "<encoding>; <codec> compressed <encoding>".
  const std::string format =
      std::string(enc) + "; " + p_.format + " compressed " + (m.channels() == 3 ? "bgr8" : enc);
  sensor_msgs_msg_dds__CompressedImage_ msg{};
  fill_header(msg.header, in.timestamp(), p_.frame_id);
  msg.format = const_cast<char*>(format.c_str());
  msg.data._buffer = bytes.data();
  msg.data._length = msg.data._maximum = static_cast<uint32_t>(bytes.size());
  msg.data._release = false;
  write(&msg, ctx);
  free_header(msg.header);
}

void DdsPublish::write_pose(const Packet& in, ProcessContext& ctx) {
  if (!in.holds<HandFramePose>())
    throw RuntimeError(std::string("input 'in': message: pose takes a HandFramePose, got ") +
                       in.type() + " (message: json sends any type with a JSON form)");
  const HandFramePose& p = in.get<HandFramePose>();
  geometry_msgs_msg_dds__PoseStamped_ msg{};
  fill_header(msg.header, in.timestamp(), p_.frame_id);
  msg.pose.position = {p.t[0] / 1000.0, p.t[1] / 1000.0, p.t[2] / 1000.0};  // mm -> m
  // Rotation matrix -> unit quaternion (Shepperd's method, the largest diagonal term first).
  const cv::Matx33d& R = p.R;
  const double tr = R(0, 0) + R(1, 1) + R(2, 2);
  double x, y, z, w;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    w = 0.25 * s, x = (R(2, 1) - R(1, 2)) / s, y = (R(0, 2) - R(2, 0)) / s,
    z = (R(1, 0) - R(0, 1)) / s;
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const double s = std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2)) * 2;
    w = (R(2, 1) - R(1, 2)) / s, x = 0.25 * s, y = (R(0, 1) + R(1, 0)) / s,
    z = (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) > R(2, 2)) {
    const double s = std::sqrt(1.0 + R(1, 1) - R(0, 0) - R(2, 2)) * 2;
    w = (R(0, 2) - R(2, 0)) / s, x = (R(0, 1) + R(1, 0)) / s, y = 0.25 * s,
    z = (R(1, 2) + R(2, 1)) / s;
  } else {
    const double s = std::sqrt(1.0 + R(2, 2) - R(0, 0) - R(1, 1)) * 2;
    w = (R(1, 0) - R(0, 1)) / s, x = (R(0, 2) + R(2, 0)) / s, y = (R(1, 2) + R(2, 1)) / s,
    z = 0.25 * s;
  }
  msg.pose.orientation = {x, y, z, w};
  write(&msg, ctx);
  free_header(msg.header);
}

void DdsPublish::write_point(const Packet& in, ProcessContext& ctx) {
  if (!in.holds<HandFeatures3D>())
    throw RuntimeError(std::string("input 'in': message: point takes a HandFeatures3D (its palm "
                                   "is sent), got ") +
                       in.type() + " (message: json sends any type with a JSON form)");
  const HandFeatures3D& f = in.get<HandFeatures3D>();
  geometry_msgs_msg_dds__PointStamped_ msg{};
  fill_header(msg.header, in.timestamp(), p_.frame_id);
  msg.point = {f.palm.x / 1000.0, f.palm.y / 1000.0, f.palm.z / 1000.0};
  write(&msg, ctx);
  free_header(msg.header);
}

void DdsPublish::write_json(const Packet& in, ProcessContext& ctx) {
  if (!in.has_json())
    throw RuntimeError(std::string("input 'in': a ") + in.type() +
                       " has no JSON form, so message: json cannot send it");
  const std::string text = in.to_json()["value"].dump();
  handflow_msgs_msg_dds__Packet_ msg{};
  fill_header(msg.header, in.timestamp(), p_.frame_id);
  msg.type = const_cast<char*>(in.type());
  msg.json = const_cast<char*>(text.c_str());
  write(&msg, ctx);
  free_header(msg.header);
}

void DdsPublish::close() {
  if (!writer_) return;
  if (parse_qos(p_.reliability, p_.depth).reliable) {
    // Everything written reaches the reliable subscribers before the end of stream does.
    const dds_return_t rc = dds_wait_for_acks(writer_.get(), DDS_SECS(10));
    if (rc == DDS_RETCODE_TIMEOUT)
      std::fprintf(stderr,
                   "handflow: warning: node '%s': topic '%s': a subscriber did not acknowledge "
                   "every sample within 10 s of the end\n",
                   id_.c_str(), wire_.c_str());
  }
  // The end of stream: dispose the key-less topic's single instance (dispose reads only the key
  // fields of the sample it is given, and there are none).
  std::vector<unsigned char> blank(descriptor(kind_)->m_size, 0);
  dds_dispose(writer_.get(), blank.data());
  if (parse_qos(p_.reliability, p_.depth).reliable) dds_wait_for_acks(writer_.get(), DDS_SECS(2));
  std::fprintf(stderr,
               "handflow: dds_publish '%s': %lld samples on %s (waited on %lld writes, %.3f s)\n",
               id_.c_str(), static_cast<long long>(sent_), wire_.c_str(),
               static_cast<long long>(blocked_), static_cast<double>(blocked_ns_) * 1e-9);
  guard_.reset();
  writer_.reset();
  topic_.reset();
  participant_.reset();
}

}  // namespace hf::dds
