// Fuzzes the graph loader and validator: any text is parsed as a graph file, validated against
// the built-in registry and, when valid, printed as DOT. A ConfigError (a clear file:line:col
// message) is the expected outcome for bad input; anything else escaping, a crash or a
// sanitizer report is a finding.
#include <cstdint>
#include <string>

#include "core/graph_config.hpp"
#include "core/registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hf::GraphConfig g = hf::parse_graph(text, "fuzz.yaml");
    const hf::ValidGraph v = hf::validate(g, hf::Registry::global());
    (void)hf::to_dot(v);
  } catch (const hf::ConfigError&) {
  }
  return 0;
}
