// dds_subscribe: a source that reads a DDS topic written by dds_publish (or by a ROS 2 node) and
// emits each message as a packet (plugins/dds/README.md). Frame f of this graph is the sample
// the publisher sent as frame f (its index travels in the header), so joins of several
// subscribers and @prev edges pair the same frames as in the one-process graph; a frame without
// a sample (lost by best effort, before this subscriber joined, or empty at the publisher) is an
// empty packet, counted as missing. The media time is the publisher's. The stream ends when the
// publisher disposes the topic (its end of stream) or goes away, or after `timeout_s` without a
// sample. Samples from a ROS 2 publisher (no handflow stamp) are numbered as they arrive.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/node.hpp"
#include "plugins/dds/dds_common.hpp"

namespace hf::dds {

struct SubscribeParams {
  std::string topic;
  int64_t domain = -1;
  std::string message = "image";
  std::string reliability = "reliable";
  int64_t depth = 4;
  double timeout_s = 0;
};

class DdsSubscribe final : public Node {
 public:
  using Params = SubscribeParams;
  static NodeSpec spec();
  explicit DdsSubscribe(const Params& p) : p_(p), kind_(parse_kind(p.message)) {}
  ~DdsSubscribe() override { close(); }
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override;

 private:
  struct Held {
    Packet value;  // its timestamp is a placeholder; the frame's own is set on emit
    Stamp stamp;
    std::string corrupt;  // why the sample could not be decoded (value empty)
  };
  // Takes the next sample into held_ (true), or sees the end (ended_), or nothing yet (false).
  bool take_one();
  Packet decode(const void* sample, Stamp& stamp) const;

  Params p_;
  Kind kind_;
  std::string id_, wire_;
  std::shared_ptr<Entity> participant_;
  Entity topic_, reader_, waitset_, readcond_;
  std::unique_ptr<TypeGuard> guard_;
  std::optional<Held> held_;
  bool ended_ = false, seen_writer_ = false;
  std::string end_reason_;
  int64_t received_ = 0, missing_ = 0, stale_ = 0, unstamped_ = 0, first_ = -1, last_ = -1;
  int64_t emitted_ = 0;
};

}  // namespace hf::dds
