// null_sink: consumes packets of any type and counts them (like GStreamer's fakesink).
//
// Inputs: in (any)   Parameters: work_us (busy-spin per frame, to simulate a slow consumer)
//
//   - id: sink
//     type: null_sink
//     inputs: { in: work.out }
#pragma once

#include <atomic>
#include <cstdint>

#include "core/node.hpp"

namespace hf::nodes {

struct NullSinkParams {
  int64_t work_us = 0;
};

class NullSink final : public Node {
 public:
  using Params = NullSinkParams;
  static NodeSpec spec();
  explicit NullSink(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;
  void reset() override { received_ = empty_ = 0; }
  int64_t received() const { return received_; }
  int64_t empty_packets() const { return empty_; }

 private:
  Params p_;
  int64_t received_ = 0, empty_ = 0;
};

}  // namespace hf::nodes
