// dds_publish: a sink that puts every packet of its input on a DDS topic as a ROS 2 message
// (plugins/dds/README.md): a Mat as sensor_msgs/msg/Image (`message: image`) or
// CompressedImage (`compressed`, JPEG or PNG by `format`), a HandFramePose as
// geometry_msgs/msg/PoseStamped (`pose`), a HandFeatures3D's palm as PointStamped (`point`), any
// type with a JSON form as handflow_msgs/msg/Packet (`json`). The frame index, media time and
// capture time travel in the header. Reliable QoS blocks the graph while subscribers are full
// (backpressure); best effort never waits. At the end of the stream (close) the writer waits for
// its reliable subscribers to acknowledge everything, then disposes the topic's instance: the
// subscribers' end of stream.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/node.hpp"
#include "plugins/dds/dds_common.hpp"

namespace hf::dds {

struct PublishParams {
  std::string topic;
  int64_t domain = -1;
  std::string message = "image";
  std::string format = "jpeg";
  int64_t quality = 90;
  std::string reliability = "reliable";
  int64_t depth = 4;
  std::string frame_id;
  int64_t wait_for_subscribers = 0;
  double wait_s = 30;
};

class DdsPublish final : public Node {
 public:
  using Params = PublishParams;
  static NodeSpec spec();
  explicit DdsPublish(const Params& p) : p_(p), kind_(parse_kind(p.message)) {}
  ~DdsPublish() override { close(); }
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override;

 private:
  void wait_for_readers(ProcessContext& ctx);
  void check_type_guard();
  void write(const void* sample, ProcessContext& ctx);
  void write_image(const Packet& in, ProcessContext& ctx);
  void write_compressed(const Packet& in, ProcessContext& ctx);
  void write_pose(const Packet& in, ProcessContext& ctx);
  void write_point(const Packet& in, ProcessContext& ctx);
  void write_json(const Packet& in, ProcessContext& ctx);

  Params p_;
  Kind kind_;
  std::string id_, wire_;
  std::shared_ptr<Entity> participant_;
  Entity topic_, writer_;
  std::unique_ptr<TypeGuard> guard_;
  bool waited_ = false;
  int64_t sent_ = 0, blocked_ = 0, blocked_ns_ = 0;
};

}  // namespace hf::dds
