#include "core/plugin.hpp"

#include <dlfcn.h>
#include <elf.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "core/log.hpp"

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
  static std::mutex mu;
  static std::set<std::string> loaded;
  std::lock_guard lock(mu);
  std::error_code ec;
  const auto canon = std::filesystem::weakly_canonical(path, ec).string();
  if (loaded.count(canon)) return;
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
  loaded.insert(canon);  // the handle stays open: registered factories live in it
  log().info("plugin {} loaded", canon);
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
