// A plugin built against a future ABI: it answers with its own version and registers nothing.
#include "core/plugin.hpp"

extern "C" __attribute__((visibility("default"))) int handflow_register_plugin(hf::PluginHost*,
                                                                               int) {
  return hf::kPluginAbiVersion + 41;
}
