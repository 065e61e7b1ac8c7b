#include "nodes/generic/null_sink.hpp"
#include "core/registry.hpp"

#include "nodes/generic/identity.hpp"

namespace hf::nodes {

NodeSpec NullSink::spec() {
  return SpecBuilder<NullSink>("null_sink", "generic")
      .summary("Consumes and counts packets of any type; optionally slow.")
      .input<AnyType>("in", "any packet")
      .param(&Params::work_us, "work_us", "busy-spin this many microseconds per frame", 0, 1e8)
      .example("- id: sink\n  type: null_sink\n  inputs: { in: work.out }")
      .build();
}

void NullSink::process(ProcessContext& ctx) {
  busy_wait_us(p_.work_us);
  ++received_;
  if (ctx.input(0).empty()) ++empty_;
}

HF_REGISTER_NODE(NullSink)

}  // namespace hf::nodes
