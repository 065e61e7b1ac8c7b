// identity: passes its input through unchanged (no copy), optionally after busy-spinning
// `work_us` microseconds, which makes it the unit of work of engine tests and benchmarks.
//
// Inputs: in (any)   Outputs: out (same packet)   Parameters: work_us, concurrency
//
//   - id: work
//     type: identity
//     inputs: { in: src.image }
//     params: { work_us: 1000 }
#pragma once

#include <cstdint>

#include "core/node.hpp"

namespace hf::nodes {

struct IdentityParams {
  int64_t work_us = 0;
};

// Spins (does not sleep) for `us` microseconds: simulated CPU work.
void busy_wait_us(int64_t us);

class Identity final : public Node {
 public:
  using Params = IdentityParams;
  static NodeSpec spec();
  explicit Identity(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

// The same node, serial: one frame at a time, in order.
class SerialIdentity final : public Node {
 public:
  using Params = IdentityParams;
  static NodeSpec spec();
  explicit SerialIdentity(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
