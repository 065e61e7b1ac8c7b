#include "nodes/io/jsonl_writer.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec JsonlWriter::spec() {
  return SpecBuilder<JsonlWriter>("jsonl_writer", "io")
      .summary(
          "Writes one JSON object per frame ({frame, t, type, value}) for any packet type with a "
          "JSON form.")
      .input<AnyType>("in", "any packet whose type has a JSON form")
      .path(&Params::path, "path", "output file (JSON Lines)", PathRole::output)
      .param(&Params::skip_empty, "skip_empty",
             "write nothing for empty packets (default: value null)")
      .example(
          "- id: log\n  type: jsonl_writer\n  inputs: { in: pose.pose }\n  params: { path: "
          "pose.jsonl }")
      .build();
}

void JsonlWriter::open(const NodeEnv& env) {
  file_ = StagedFile(env.output_path(p_.path));
}

void JsonlWriter::process(ProcessContext& ctx) {
  const Packet& p = ctx.input(0);
  if (p.empty() && p_.skip_empty) return;
  if (!p.empty() && !p.has_json())
    throw RuntimeError(std::string("input 'in': packets of type ") + p.type() +
                       " have no JSON form");
  if (!out_.is_open()) {
    out_.open(file_.staging());
    if (!out_) throw RuntimeError("cannot write '" + file_.final_path().string() + "'");
  }
  out_ << p.to_json().dump() << '\n';
}

void JsonlWriter::close() {
  if (!out_.is_open()) return;
  out_.close();
  file_.commit();
}

HF_REGISTER_NODE(JsonlWriter)

}  // namespace hf::nodes
