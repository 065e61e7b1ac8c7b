// dds_subscribe (dds_subscribe.hpp, plugins/dds/README.md).
#include "plugins/dds/dds_subscribe.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "plugins/dds/wire_types.hpp"

namespace hf::dds {

namespace {

// sensor_msgs/image_encodings -> OpenCV type; -1 when handflow has no such image.
int cv_type_of(const std::string& e) {
  if (e == "mono8" || e == "8UC1") return CV_8UC1;
  if (e == "bgr8" || e == "8UC3") return CV_8UC3;
  if (e == "rgb8") return CV_8UC3;  // converted to BGR below
  if (e == "bgra8" || e == "8UC4") return CV_8UC4;
  if (e == "mono16" || e == "16UC1") return CV_16UC1;
  if (e == "16SC1") return CV_16SC1;
  if (e == "32FC1") return CV_32FC1;
  return -1;
}

std::optional<ParamIssue> check_params(const SubscribeParams& p) {
  if (auto why = topic_issue(p.topic); !why.empty()) return ParamIssue{"topic", why};
  return std::nullopt;
}

// A sample that cannot become a packet (a corrupt image, bad JSON): the reason.
struct Undecodable {
  std::string why;
};

}  // namespace

NodeSpec DdsSubscribe::spec() {
  return SpecBuilder<DdsSubscribe>("dds_subscribe", "io")
      .summary(
          "Reads a DDS topic (Cyclone DDS; rt/<topic>) that dds_publish or a ROS 2 node writes "
          "and emits each message: sensor_msgs Image and CompressedImage as a Mat, "
          "geometry_msgs PoseStamped and PointStamped as RosPoseStamped/RosPointStamped, "
          "handflow_msgs Packet as WireJson (the sender's JSON form). Frame f is the publisher's "
          "frame f (joins and @prev pair as before the hop); a frame without a sample is empty "
          "and counted as missing. Ends when the publisher ends its stream or goes away, or "
          "after timeout_s without a sample. plugins/dds/README.md")
      .reference("plugins/dds/README.md; ROS 2 rosidl_generator_dds_idl type names")
      .output<AnyType>("out",
                       "Mat (image, compressed), RosPoseStamped (pose), RosPointStamped (point) "
                       "or WireJson (json)")
      .param(&Params::topic, "topic", "ROS 2 topic name, without the rt/ prefix")
      .param(&Params::domain, "domain", "DDS domain id; -1 = ROS_DOMAIN_ID (0 when unset)", -1, 232)
      .choice(&Params::message, "message",
              "the ROS 2 message the topic carries (as dds_publish's `message`); another type "
              "on the topic is refused",
              {"image", "compressed", "pose", "point", "json"})
      .choice(&Params::reliability, "reliability",
              "reliable (the publisher waits while this reader holds `depth` unread samples: "
              "backpressure, nothing lost) or best_effort (the oldest unread samples are dropped "
              "beyond `depth`, counted as missing)",
              {"reliable", "best_effort"})
      .param(&Params::depth, "depth", "samples that may wait for the graph (the edge's capacity)",
             1, 10000)
      .param(&Params::timeout_s, "timeout_s",
             "end the stream after this long without a sample (s; 0 = wait for the publisher's "
             "end of stream, or Ctrl-C)",
             0, 86400)
      .check(check_params)
      .example(
          "- id: left\n  type: dds_subscribe\n  params: { topic: ng2014/left, message: image }")
      .build();
}

void DdsSubscribe::open(const NodeEnv& env) {
  id_ = env.node_id;
  wire_ = wire_topic(p_.topic);
  const uint32_t domain = resolve_domain(p_.domain, id_);
  participant_ = participant(domain);
  const dds_entity_t pp = participant_->get();
  const std::string what = "node '" + id_ + "': topic '" + wire_ + "'";
  topic_ = create_topic(pp, kind_, wire_, what);
  dds_qos_t* qos = endpoint_qos(parse_qos(p_.reliability, p_.depth));
  const dds_entity_t r = dds_create_reader(pp, topic_.get(), qos, nullptr);
  dds_delete_qos(qos);
  reader_ = Entity(check_rc(r, what + ": cannot create the reader"));
  waitset_ = Entity(check_rc(dds_create_waitset(pp), what + ": waitset"));
  readcond_ = Entity(
      check_rc(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), what + ": read condition"));
  check_rc(dds_waitset_attach(waitset_.get(), readcond_.get(), 0), what + ": waitset");
  guard_ = std::make_unique<TypeGuard>(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, wire_,
                                       descriptor(kind_)->m_typename);
}

Packet DdsSubscribe::decode(const void* sample, Stamp& stamp) const {
  const Timestamp ts{};
  switch (kind_) {
    case Kind::image: {
      const auto& m = *static_cast<const sensor_msgs_msg_dds__Image_*>(sample);
      stamp = read_header(m.header);
      const std::string enc = m.encoding ? m.encoding : "";
      const int type = cv_type_of(enc);
      if (type < 0) throw Undecodable{"encoding '" + enc + "' has no handflow image type"};
      cv::Mat out(static_cast<int>(m.height), static_cast<int>(m.width), type);
      const size_t row = out.cols * out.elemSize();
      if (m.step < row || uint64_t{m.step} * m.height > m.data._length)
        throw Undecodable{"a " + std::to_string(m.width) + "x" + std::to_string(m.height) + " " +
                          enc + " image with step " + std::to_string(m.step) + " and " +
                          std::to_string(m.data._length) + " bytes of data"};
      for (int y = 0; y < out.rows; ++y)
        std::memcpy(out.ptr(y), m.data._buffer + size_t{m.step} * y, row);
      if (enc == "rgb8") cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
      return Packet::make(std::move(out), ts);
    }
    case Kind::compressed: {
      const auto& m = *static_cast<const sensor_msgs_msg_dds__CompressedImage_*>(sample);
      stamp = read_header(m.header);
      const cv::Mat bytes(1, static_cast<int>(m.data._length), CV_8UC1, m.data._buffer);
      cv::Mat out = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
      if (out.empty())
        throw Undecodable{"a " + std::to_string(m.data._length) + "-byte '" +
                          std::string(m.format ? m.format : "") + "' image that does not decode"};
      return Packet::make(std::move(out), ts);
    }
    case Kind::pose: {
      const auto& m = *static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(sample);
      stamp = read_header(m.header);
      RosPose p;
      p.position[0] = m.pose.position.x, p.position[1] = m.pose.position.y,
      p.position[2] = m.pose.position.z;
      p.orientation[0] = m.pose.orientation.x, p.orientation[1] = m.pose.orientation.y,
      p.orientation[2] = m.pose.orientation.z, p.orientation[3] = m.pose.orientation.w;
      p.frame_id = stamp.frame_id;
      return Packet::make(std::move(p), ts);
    }
    case Kind::point: {
      const auto& m = *static_cast<const geometry_msgs_msg_dds__PointStamped_*>(sample);
      stamp = read_header(m.header);
      RosPoint p;
      p.point[0] = m.point.x, p.point[1] = m.point.y, p.point[2] = m.point.z;
      p.frame_id = stamp.frame_id;
      return Packet::make(std::move(p), ts);
    }
    case Kind::json: {
      const auto& m = *static_cast<const handflow_msgs_msg_dds__Packet_*>(sample);
      stamp = read_header(m.header);
      WireJson w;
      w.type = m.type ? m.type : "";
      w.value = nlohmann::json::parse(m.json ? m.json : "", nullptr, false);
      if (w.value.is_discarded()) throw Undecodable{"a " + w.type + " whose JSON does not parse"};
      return Packet::make(std::move(w), ts);
    }
  }
  return Packet();
}

bool DdsSubscribe::take_one() {
  void* samples[1] = {nullptr};
  dds_sample_info_t info{};
  const dds_return_t n = dds_take(reader_.get(), samples, &info, 1, 1);
  if (n < 0) check_rc(n, "node '" + id_ + "': topic '" + wire_ + "': take failed");
  if (n == 0) {
    // No unread sample. A disposed instance or one without writers ends the stream once its
    // samples are all taken (Cyclone marks the state on the last valid sample when there is
    // one, else on an invalid sample).
    return false;
  }
  seen_writer_ = true;
  bool got = false;
  if (info.valid_data) {
    Stamp stamp;
    try {
      Packet p = decode(samples[0], stamp);
      held_ = Held{std::move(p), stamp, ""};
      got = true;
    } catch (const Undecodable& u) {
      held_ = Held{Packet(), stamp, u.why};  // process() reports it as a corrupt input
      got = true;
    }
    ++received_;
  }
  const bool not_alive = info.instance_state != DDS_IST_ALIVE;
  dds_return_loan(reader_.get(), samples, n);
  if (not_alive) {
    // Only the end when nothing else is queued: look once more.
    void* more[1] = {nullptr};
    dds_sample_info_t more_info{};
    const dds_return_t m = dds_read(reader_.get(), more, &more_info, 1, 1);
    if (m > 0) dds_return_loan(reader_.get(), more, m);
    if (m <= 0) {
      ended_ = true;
      end_reason_ = info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED
                        ? "the publisher ended the stream"
                        : "the publisher went away";
    }
  }
  return got;
}

void DdsSubscribe::process(ProcessContext& ctx) {
  const int64_t f = ctx.frame();
  auto last_sample = std::chrono::steady_clock::now();
  int64_t polls = 0;
  for (;;) {
    if (held_) {
      Stamp& s = held_->stamp;
      if (s.frame < 0) {  // a ROS 2 publisher: numbered as they come
        s.frame = f;
        ++unstamped_;
      }
      if (s.frame == f) {
        ctx.set_media_time(s.media_s);
        if (!held_->corrupt.empty()) {
          ctx.corrupt_input("topic '" + wire_ + "' frame " + std::to_string(f) + ": " +
                            held_->corrupt);
        } else {
          ctx.emit("out", std::move(held_->value));
        }
        if (first_ < 0) first_ = f;
        last_ = f;
        ++emitted_;
        held_.reset();
        return;
      }
      if (s.frame > f) {  // frame f never came (lost, before we joined, or not sent)
        ++missing_;
        return;
      }
      ++stale_;  // an index already passed (a restarted publisher): not this stream's
      held_.reset();
      continue;
    }
    if (ended_) {
      std::fprintf(stderr, "handflow: dds_subscribe '%s': %s\n", id_.c_str(), end_reason_.c_str());
      ctx.end_of_stream();
      return;
    }
    if (take_one()) continue;
    if (ended_) continue;
    if ((polls++ & 7) == 0)
      if (auto m = guard_->mismatch()) throw RuntimeError(*m);
    if (ctx.stopping()) {
      ctx.end_of_stream();
      return;
    }
    if (p_.timeout_s > 0 && std::chrono::steady_clock::now() - last_sample >
                                std::chrono::duration<double>(p_.timeout_s)) {
      ended_ = true;
      end_reason_ = "no sample for timeout_s " + std::to_string(p_.timeout_s) + " s";
      continue;
    }
    dds_waitset_wait(waitset_.get(), nullptr, 0, DDS_MSECS(10));
  }
}

void DdsSubscribe::close() {
  if (!reader_) return;
  std::fprintf(stderr,
               "handflow: dds_subscribe '%s': %lld samples on %s, frames %lld..%lld, %lld "
               "missing, %lld stale\n",
               id_.c_str(), static_cast<long long>(received_), wire_.c_str(),
               static_cast<long long>(first_), static_cast<long long>(last_),
               static_cast<long long>(missing_), static_cast<long long>(stale_));
  guard_.reset();
  readcond_.reset();
  waitset_.reset();
  reader_.reset();
  topic_.reset();
  participant_.reset();
}

}  // namespace hf::dds
