#include "core/plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <set>
#include <sstream>

namespace hf {

namespace {
using EntryFn = int (*)(PluginHost*, int);
constexpr const char* kEntry = "handflow_register_plugin";
}  // namespace

void load_plugin(const std::filesystem::path& path, Registry& reg) {
  static std::mutex mu;
  static std::set<std::string> loaded;
  std::lock_guard lock(mu);
  std::error_code ec;
  const auto canon = std::filesystem::weakly_canonical(path, ec).string();
  if (loaded.count(canon)) return;
  if (!std::filesystem::exists(path)) throw ConfigError(path.string(), "plugin file not found");
  void* handle = dlopen(canon.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw ConfigError(path.string(), std::string("cannot load plugin: ") + dlerror());
  auto entry = reinterpret_cast<EntryFn>(dlsym(handle, kEntry));
  if (!entry) {
    dlclose(handle);
    throw ConfigError(path.string(),
                      std::string("not a handflow plugin: it does not export '") + kEntry + "'");
  }
  PluginHost host{&reg, path.string()};
  int rc = 0;
  try {
    rc = entry(&host, kPluginAbiVersion);
  } catch (const std::exception& e) {
    throw ConfigError(path.string(), std::string("plugin registration failed: ") + e.what());
  }
  if (rc != 0) {
    dlclose(handle);
    throw ConfigError(path.string(), "plugin was built for plugin ABI version " +
                                         std::to_string(rc) + ", this handflow has version " +
                                         std::to_string(kPluginAbiVersion) +
                                         "; rebuild the plugin");
  }
  loaded.insert(canon);  // the handle stays open: registered factories live in it
}

std::vector<std::string> load_plugins_from_env(Registry& reg) {
  std::vector<std::string> out;
  const char* env = std::getenv("HANDFLOW_PLUGIN_PATH");
  if (!env || !*env) return out;
  std::stringstream ss(env);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty() || !std::filesystem::is_directory(dir)) continue;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".so") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      load_plugin(f, reg);
      out.push_back(f.string());
    }
  }
  return out;
}

}  // namespace hf
