// jsonl_writer: one JSON object per frame, {"frame", "t", "type", "value"}, for any packet
// type with a JSON form. The file appears under its name at close, and only when every line was
// written (a failed or short write, e.g. a full disk, stops the run and leaves the .partial file).
// docs/outputs.md documents the line fields and every type's JSON form (fields, units, frames).
//
// Inputs: in (any)   Parameters: path, skip_empty
//
//   - id: log
//     type: jsonl_writer
//     inputs: { in: pose.pose }
//     params: { path: pose.jsonl }
#pragma once

#include <cstdio>
#include <string>

#include "core/node.hpp"
#include "nodes/io/staged_file.hpp"

namespace hf::nodes {

struct JsonlWriterParams {
  std::string path = "output.jsonl";
  bool skip_empty = false;
};

class JsonlWriter final : public Node {
 public:
  using Params = JsonlWriterParams;
  static NodeSpec spec();
  explicit JsonlWriter(const Params& p) : p_(p) {}
  ~JsonlWriter() override {
    if (out_) std::fclose(out_);
  }
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override;

 private:
  Params p_;
  StagedFile file_;
  std::FILE* out_ = nullptr;
  bool failed_ = false;  // a write failed: close() keeps the .partial file
};

}  // namespace hf::nodes
