// Bad plugins are refused with a clear message; HANDFLOW_PLUGIN_PATH loads a folder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/plugin.hpp"

namespace {

std::string load_error(const std::string& path) {
  try {
    hf::load_plugin(path);
  } catch (const hf::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginLoader, WrongAbiVersionIsRefused) {
  const std::string e = load_error(std::string(TEST_PLUGIN_DIR) + "/bad_abi_plugin.so");
  const int v = hf::kPluginAbiVersion;  // the bad plugin claims v + 41
  EXPECT_NE(e.find("plugin was built for plugin ABI version " + std::to_string(v + 41) +
                   ", this handflow has version " + std::to_string(v) + "; rebuild the plugin"),
            std::string::npos)
      << e;
}

TEST(PluginLoader, MissingEntryPointIsRefused) {
  const std::string e = load_error(std::string(TEST_PLUGIN_DIR) + "/no_entry_plugin.so");
  EXPECT_NE(e.find("not a handflow plugin: it does not export 'handflow_register_plugin'"),
            std::string::npos)
      << e;
}

TEST(PluginLoader, MissingFileAndNonLibraryAreRefused) {
  EXPECT_NE(load_error("/nonexistent/x.so").find("/nonexistent/x.so: plugin file not found"),
            std::string::npos);
  const std::string e = load_error(std::string(HANDFLOW_SOURCE_DIR_FOR_TEST));
  EXPECT_NE(e.find("truncated or not an ELF shared object (no ELF magic number)"),
            std::string::npos)
      << e;
}

TEST(PluginLoader, EnvironmentPathLoadsEveryPluginInTheFolder) {
  setenv("HANDFLOW_PLUGIN_PATH", HANDFLOW_PLUGIN_DIR, 1);
  const auto loaded = hf::load_plugins_from_env();
  unsetenv("HANDFLOW_PLUGIN_PATH");
  EXPECT_FALSE(loaded.empty());
  EXPECT_NE(hf::Registry::global().find("example_invert"), nullptr);
}

}  // namespace
