#include "nodes/io/jsonl_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/log.hpp"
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
  if (!out_) {
    const int fd = file_.create();
    out_ = ::fdopen(fd, "w");
    if (!out_) {
      const int err = errno;  // before close() can change it
      ::close(fd);
      throw RuntimeError(file_.failure(std::strerror(err)));
    }
  }
  const std::string line = p.to_json().dump() + '\n';
  if (std::fwrite(line.data(), 1, line.size(), out_) != line.size()) {
    failed_ = true;
    throw RuntimeError(file_.failure(std::strerror(errno)));
  }
}

void JsonlWriter::close() {
  if (!out_) return;
  // Flushed and synced before the rename: a full disk shows here for the last buffered lines.
  int err = 0;
  if (std::fflush(out_) != 0 || ::fsync(::fileno(out_)) != 0) err = errno;
  if (std::fclose(out_) != 0 && err == 0) err = errno;
  out_ = nullptr;
  if (failed_) throw RuntimeError(file_.failure("a line could not be written"));
  if (err != 0) throw RuntimeError(file_.failure(std::strerror(err)));
  file_.commit();
  log().info("wrote {}", file_.final_path().string());
}

HF_REGISTER_NODE(JsonlWriter)

}  // namespace hf::nodes
