// Plugins: shared libraries that add node types. A plugin exports exactly one C function,
//
//   extern "C" int handflow_register_plugin(hf::PluginHost* host, int abi_version);
//
// (write it with HF_PLUGIN_ENTRY). The loader passes kPluginAbiVersion; the plugin returns 0
// after registering its nodes with host->add(spec), or non-zero when it was built against
// another ABI. No static initialisers cross the library boundary: nodes registered with
// HF_REGISTER_NODE inside a plugin would go to the plugin's own copy of nothing, so a plugin
// lists its nodes explicitly in its entry function.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/registry.hpp"

namespace hf {

// Bump when Node, NodeSpec, Packet or Registry change layout.
inline constexpr int kPluginAbiVersion = 5;

struct PluginHost {
  Registry* registry;
  std::string origin;  // the plugin's path, for messages
  void add(NodeSpec spec) { registry->add(std::move(spec), origin); }
};

// Loads one plugin by path; throws ConfigError (missing file, missing symbol, ABI mismatch,
// registration failure). Loading the same path twice is a no-op.
void load_plugin(const std::filesystem::path& path, Registry& reg = Registry::global());
// Loads every *.so in plugin_folders().
std::vector<std::string> load_plugins_from_env(Registry& reg = Registry::global());

// The folders plugins load from by default: those of HANDFLOW_PLUGIN_PATH (':'-separated) when
// it is set, else the installed layout's <prefix>/lib/handflow/plugins beside the running
// binary's <prefix>/bin (when it exists).
std::vector<std::filesystem::path> plugin_folders();

// The plugin files that provide node type `type`, among plugin_folders() and the build tree's
// plugins/ folder beside the binary: each is loaded once, into a registry of its own (the
// global one is not touched), and its node types remembered. For "unknown node type" messages.
std::vector<std::string> plugins_providing(const std::string& type);

// What to tell a user who named node type `type` that is not registered in `reg`: " (plugin P
// provides it: --plugin P, or plugins: [P] in the graph)" when a plugin does, else "; did you
// mean: a, b (plugin P)?" over the registered and the plugins' types, else "".
std::string unknown_type_hint(const std::string& type, const Registry& reg = Registry::global());

}  // namespace hf

#define HF_PLUGIN_ENTRY(host_var)                                                 \
  static void hf_plugin_register(::hf::PluginHost& host_var);                     \
  extern "C" __attribute__((visibility("default"))) int handflow_register_plugin( \
      ::hf::PluginHost* host, int abi_version) {                                  \
    if (abi_version != ::hf::kPluginAbiVersion) return ::hf::kPluginAbiVersion;   \
    hf_plugin_register(*host);                                                    \
    return 0;                                                                     \
  }                                                                               \
  static void hf_plugin_register(::hf::PluginHost& host_var)
