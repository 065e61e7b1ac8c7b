// A plugin with a failure-injection node, so CLI tests can make a real `handflow run` fail
// on a chosen frame.
#include "core/plugin.hpp"

namespace {

struct FailParams {
  int64_t fail_at = 17;
};

class FailAtFrame final : public hf::Node {
 public:
  using Params = FailParams;
  static hf::NodeSpec spec() {
    return hf::SpecBuilder<FailAtFrame>("fail_at_frame", "test")
        .summary("test: passes packets through and throws on frame `fail_at`")
        .input<hf::AnyType>("in", "any")
        .output_like("out", "in", "the same packet")
        .param(&Params::fail_at, "fail_at", "frame that throws", 0, 1e12)
        .build();
  }
  explicit FailAtFrame(const Params& p) : p_(p) {}
  void process(hf::ProcessContext& ctx) override {
    if (ctx.frame() == p_.fail_at) throw hf::RuntimeError("injected failure");
    ctx.emit("out", ctx.input(0));
  }

 private:
  Params p_;
};

}  // namespace

HF_PLUGIN_ENTRY(host) {
  host.add(FailAtFrame::spec());
}
