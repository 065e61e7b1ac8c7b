#include "core/plugin.hpp"

#include <dlfcn.h>
#include <elf.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "core/log.hpp"
#include "core/suggest.hpp"

namespace hf {

namespace {
using EntryFn = int (*)(PluginHost*, int);
constexpr const char* kEntry = "handflow_register_plugin";

#if defined(__x86_64__)
constexpr uint16_t kMachine = EM_X86_64;
constexpr const char* kMachineName = "x86_64";
#elif defined(__aarch64__)
constexpr uint16_t kMachine = EM_AARCH64;
constexpr const char* kMachineName = "aarch64";
#endif

[[noreturn]] void not_a_plugin(const std::filesystem::path& path, const std::string& why) {
  throw ConfigError("plugin '" + path.string() + "': truncated or not an ELF shared object (" +
                    why + ")");
}

// dlopen maps a library's segments and reads them as memory: a file shorter than its headers say
// (a copy cut short, a download in progress) faults with SIGBUS inside the loader, where nothing
// can catch it. So the file must be a 64-bit little-endian ELF shared object for this machine
// whose section header table and every segment lie within it.
void check_elf(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::is_regular_file(st)) not_a_plugin(path, "not a regular file");
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) not_a_plugin(path, "cannot read its size: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  Elf64_Ehdr eh{};
  if (!in || !in.read(reinterpret_cast<char*>(&eh), sizeof eh))
    not_a_plugin(path,
                 "the file is " + std::to_string(size) + " bytes, shorter than an ELF header");
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) not_a_plugin(path, "no ELF magic number");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB)
    not_a_plugin(path, "not a 64-bit little-endian ELF file");
  if (eh.e_type != ET_DYN) not_a_plugin(path, "an ELF file, but not a shared object");
#if defined(__x86_64__) || defined(__aarch64__)
  if (eh.e_machine != kMachine)
    not_a_plugin(path, std::string("built for ELF machine ") + std::to_string(eh.e_machine) +
                           ", not " + kMachineName);
#endif
  const auto ends_within = [&](uint64_t offset, uint64_t length, const std::string& what) {
    if (offset > size || length > size - offset)
      not_a_plugin(path, "the file is " + std::to_string(size) + " bytes, but its " + what +
                             " ends at byte " + std::to_string(offset + length));
  };
  if (eh.e_phnum > 0 && eh.e_phentsize != sizeof(Elf64_Phdr))
    not_a_plugin(path, "unexpected program header size " + std::to_string(eh.e_phentsize));
  ends_within(eh.e_phoff, uint64_t{eh.e_phnum} * eh.e_phentsize, "program header table");
  uint64_t sections = eh.e_shnum;
  if (eh.e_shoff != 0) {
    if (eh.e_shentsize != sizeof(Elf64_Shdr))
      not_a_plugin(path, "unexpected section header size " + std::to_string(eh.e_shentsize));
    ends_within(eh.e_shoff, sizeof(Elf64_Shdr), "section header table");
    if (sections == 0) {  // 65,280 sections or more: the count is in section 0's sh_size
      Elf64_Shdr first{};
      in.seekg(static_cast<std::streamoff>(eh.e_shoff));
      if (!in.read(reinterpret_cast<char*>(&first), sizeof first))
        not_a_plugin(path, "cannot read section header 0");
      sections = first.sh_size;
    }
    if (sections > size / sizeof(Elf64_Shdr))
      not_a_plugin(path, "the file is " + std::to_string(size) + " bytes, too short for its " +
                             std::to_string(sections) + " section headers");
    ends_within(eh.e_shoff, sections * sizeof(Elf64_Shdr), "section header table");
  }
  in.seekg(static_cast<std::streamoff>(eh.e_phoff));
  for (int i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph{};
    if (!in.read(reinterpret_cast<char*>(&ph), sizeof ph))
      not_a_plugin(path, "cannot read program header " + std::to_string(i));
    ends_within(ph.p_offset, ph.p_filesz, "segment " + std::to_string(i));
  }
}
}  // namespace

void load_plugin(const std::filesystem::path& path, Registry& reg) {
  static std::recursive_mutex mu;
  static std::set<std::pair<const Registry*, std::string>> loaded;  // per registry
  std::lock_guard lock(mu);
  std::error_code ec;
  const auto canon = std::filesystem::weakly_canonical(path, ec).string();
  if (loaded.count({&reg, canon})) return;
  if (!std::filesystem::exists(path)) throw ConfigError(path.string(), "plugin file not found");
  check_elf(path);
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
  loaded.insert({&reg, canon});  // the handle stays open: registered factories live in it
  log().info("plugin {} loaded", canon);
}

namespace {

std::vector<std::filesystem::path> so_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".so") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::filesystem::path binary_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::vector<std::filesystem::path> plugin_folders() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("HANDFLOW_PLUGIN_PATH")) {
    std::stringstream ss(env);
    for (std::string dir; std::getline(ss, dir, ':');)
      if (!dir.empty()) dirs.emplace_back(dir);
    return dirs;
  }
  const auto bin = binary_dir();
  if (!bin.empty() && bin.filename() == "bin") {
    const auto installed = bin.parent_path() / "lib" / "handflow" / "plugins";
    std::error_code ec;
    if (std::filesystem::is_directory(installed, ec)) dirs.push_back(installed);
  }
  return dirs;
}

std::vector<std::string> load_plugins_from_env(Registry& reg) {
  std::vector<std::string> out;
  for (const auto& dir : plugin_folders())
    for (const auto& f : so_files(dir)) {
      load_plugin(f, reg);
      out.push_back(f.string());
    }
  return out;
}

namespace {

// Every plugin file in plugin_folders() and the build tree's plugins/, with the node types it
// registers (loaded once each into a registry of its own).
const std::map<std::string, std::vector<std::string>>& plugin_index() {
  static std::mutex mu;
  static std::map<std::string, std::vector<std::string>> index;  // plugin file -> its node types
  static std::vector<std::unique_ptr<Registry>> scratch;         // kept: factories live in them
  std::lock_guard lock(mu);
  std::vector<std::filesystem::path> dirs = plugin_folders();
  if (const auto bin = binary_dir(); !bin.empty()) dirs.push_back(bin / "plugins");
  for (const auto& dir : dirs)
    for (const auto& f : so_files(dir)) {
      const std::string key = f.lexically_normal().string();
      if (index.count(key)) continue;
      auto& names = index[key];
      scratch.push_back(std::make_unique<Registry>());
      try {
        load_plugin(f, *scratch.back());
        for (const NodeSpec* s : scratch.back()->all()) names.push_back(s->name);
      } catch (const std::exception&) {  // not a loadable plugin: it provides nothing
      }
    }
  return index;
}

}  // namespace

std::vector<std::string> plugins_providing(const std::string& type) {
  std::vector<std::string> found;
  for (const auto& [file, names] : plugin_index())
    if (std::find(names.begin(), names.end(), type) != names.end()) found.push_back(file);
  return found;
}

std::string unknown_type_hint(const std::string& type, const Registry& reg) {
  if (const auto found = plugins_providing(type); !found.empty())
    return " (plugin " + found.front() + " provides it: --plugin " + found.front() +
           ", or plugins: [" + found.front() + "] in the graph)";
  std::vector<std::string> names;
  std::map<std::string, std::string> from;  // a plugin's type -> the plugin
  for (const NodeSpec* s : reg.all()) names.push_back(s->name);
  for (const auto& [file, types] : plugin_index())
    for (const auto& t : types)
      if (!reg.find(t) && from.emplace(t, file).second) names.push_back(t);
  const auto near = closest_names(type, names);
  std::string hint;
  for (size_t i = 0; i < near.size(); ++i) {
    hint += (i ? ", " : "; did you mean: ") + near[i];
    if (from.count(near[i])) hint += " (plugin " + from[near[i]] + ")";
  }
  return near.empty() ? hint : hint + "?";
}

}  // namespace hf
