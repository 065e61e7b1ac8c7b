#include "plugins/freenect/fakenect_check.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace hf::kinect {

bool fakenect_loaded() {
  void* lib = dlopen("libfreenect.so.0.5", RTLD_LAZY | RTLD_NOLOAD);
  if (!lib) return false;
  const bool fake = dlsym(lib, "freenect_list_device_attributes") == nullptr;
  dlclose(lib);
  return fake;
}

void check_fakenect_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string where = "fakenect recording '" + dir + "' (FAKENECT_PATH)";
  if (dir.empty())
    throw RuntimeError(
        "the fakenect replay library is loaded but FAKENECT_PATH is not set: set it to a "
        "recording folder (fakenect-record, or handflow render-dataset rgbd SEQ DIR --format "
        "fakenect)");
  if (!fs::is_directory(dir)) throw RuntimeError(where + ": no such folder");
  std::ifstream index(fs::path(dir) / "INDEX.txt");
  if (!index) throw RuntimeError(where + ": no INDEX.txt");
  std::string line;
  int line_no = 0, frames = 0;
  while (std::getline(index, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::string at = where + ": INDEX.txt:" + std::to_string(line_no) + " '" + line + "'";
    const char type = line[0];
    if (line.size() < 3 || line[1] != '-' || (type != 'r' && type != 'd' && type != 'a'))
      throw RuntimeError(at + ": not an r-/d-/a-<time>-<timestamp> file name");
    std::error_code ec;
    const auto size = fs::file_size(fs::path(dir) / line, ec);
    if (ec) throw RuntimeError(at + ": file missing");
    // fakenect copies the payload after a one-line header: 640x480 RGB or 16-bit depth.
    const uintmax_t payload = type == 'r' ? 640u * 480 * 3 : type == 'd' ? 640u * 480 * 2 : 0;
    if (size < payload + (payload ? 8 : 1))
      throw RuntimeError(at + ": " + std::to_string(size) + " bytes, too short for a " +
                         (type == 'r'   ? "640x480 RGB frame"
                          : type == 'd' ? "depth frame"
                                        : "dump"));
    if (type != 'a') {
      std::ifstream f(fs::path(dir) / line, std::ios::binary);
      char head[32] = {};
      f.read(head, sizeof head);
      const std::string h(head, sizeof head);
      if (h.compare(0, 2, type == 'r' ? "P6" : "P5") != 0 || h.find('\n') == std::string::npos)
        throw RuntimeError(at + ": no '" + (type == 'r' ? "P6" : "P5") +
                           " 640 480 ...' header line");
      ++frames;
    }
  }
  if (frames == 0) throw RuntimeError(where + ": INDEX.txt lists no frames");
}

}  // namespace hf::kinect
