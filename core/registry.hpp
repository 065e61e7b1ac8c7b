// The node registry: every node type by name. Built-in nodes register with one line in their
// .cpp (HF_REGISTER_NODE); plugins register through the function they export (core/plugin.hpp).
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "core/node.hpp"

namespace hf {

class Registry {
 public:
  // The process-wide registry the CLI and scheduler use.
  static Registry& global();

  // Throws ConfigError when the name is taken (`origin` says who tried: "built-in", a plugin path).
  void add(NodeSpec spec, const std::string& origin = "built-in");
  const NodeSpec* find(const std::string& name) const;
  // Throws ConfigError listing the closest registered names.
  const NodeSpec& get(const std::string& name) const;
  std::vector<const NodeSpec*> all() const;  // sorted by name
  // Up to `n` registered names closest to `name` (edit distance), best first.
  std::vector<std::string> closest(const std::string& name, size_t n = 3) const;

 private:
  mutable std::mutex mu_;
  std::map<std::string, NodeSpec> specs_;
  std::map<std::string, std::string> origin_;
};

namespace detail {
struct Registrar {
  explicit Registrar(NodeSpec spec) { Registry::global().add(std::move(spec)); }
};
}  // namespace detail

// Edit distance between two strings (for "did you mean").
size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace hf

#define HF_CONCAT_INNER(a, b) a##b
#define HF_CONCAT(a, b) HF_CONCAT_INNER(a, b)
// Registers node class N (which has `static hf::NodeSpec spec()`) in the global registry.
#define HF_REGISTER_NODE(N) \
  static const ::hf::detail::Registrar HF_CONCAT(hf_registrar_, __LINE__){N::spec()};
