#include "nodes/generic/identity.hpp"
#include "core/registry.hpp"

#include "core/profiler.hpp"

namespace hf::nodes {

void busy_wait_us(int64_t us) {
  if (us <= 0) return;
  const int64_t until = now_ns() + us * 1000;
  while (now_ns() < until) {
  }
}

namespace {
template <class N>
NodeSpec identity_spec(const char* name, const char* summary) {
  return SpecBuilder<N>(name, "generic")
      .summary(summary)
      .template input<AnyType>("in", "any packet")
      .output_like("out", "in", "the input packet, unchanged")
      .param(&IdentityParams::work_us, "work_us",
             "busy-spin this many microseconds per frame (0 = none)", 0, 1e8)
      .example(std::string("- id: work\n  type: ") + name +
               "\n  inputs: { in: src.image }\n  params: { work_us: 1000 }")
      .build();
}
}  // namespace

NodeSpec Identity::spec() {
  NodeSpec s = identity_spec<Identity>(
      "identity",
      "Passes its input through (no copy), optionally after busy work; frames run in parallel.");
  s.concurrency = Concurrency::parallel;
  return s;
}

void Identity::process(ProcessContext& ctx) {
  busy_wait_us(p_.work_us);
  ctx.emit("out", ctx.input(0));
}

NodeSpec SerialIdentity::spec() {
  return identity_spec<SerialIdentity>(
      "serial_identity",
      "Passes its input through (no copy), optionally after busy work; one frame at a time.");
}

void SerialIdentity::process(ProcessContext& ctx) {
  busy_wait_us(p_.work_us);
  ctx.emit("out", ctx.input(0));
}

HF_REGISTER_NODE(Identity)
HF_REGISTER_NODE(SerialIdentity)

}  // namespace hf::nodes
