// Fuzzes `--set id.param=value` and `--swap id=type`: each input line is one argument (a line
// starting with "swap " is a --swap, any other a --set), applied in order to a small valid graph
// that has a source, a filter, writers and a feedback edge, which is then validated. Bad
// arguments must end in ConfigError.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/graph_config.hpp"
#include "core/registry.hpp"

namespace {
const char* const kGraph = R"(graph: fuzz_args
nodes:
  - id: src
    type: test_source
    params: { frames: 3, width: 32, height: 24 }
  - id: work
    type: identity
    inputs: { in: src.image }
  - id: frames
    type: image_writer
    inputs: { image: work.out }
    params: { path: "f/%03d.png" }
  - id: video
    type: video_writer
    inputs: { image: src.image }
  - id: log
    type: jsonl_writer
    inputs: { in: work.out }
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hf::GraphConfig base = hf::parse_graph(kGraph, "fuzz_args.yaml");
  hf::GraphConfig g = base;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  std::vector<std::string> notes;
  try {
    for (int n = 0; n < 16 && std::getline(in, line); ++n) {
      if (line.rfind("swap ", 0) == 0)
        hf::apply_swap(g, line.substr(5), &notes);
      else
        hf::apply_set(g, line);
    }
    (void)hf::to_dot(hf::validate(g, hf::Registry::global()));
  } catch (const hf::ConfigError&) {
  }
  return 0;
}
