#include "nodes/io/staged_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"
#include "core/log.hpp"

namespace hf::nodes {

StagedFile::StagedFile(std::filesystem::path final_path) : final_(std::move(final_path)) {
  staging_ = final_;
  staging_.replace_filename(final_.stem().string() + ".partial" + final_.extension().string());
}

int StagedFile::create() const {
  // unlink() removes a symlink itself, never its target; ENOENT is the usual case.
  if (::unlink(staging_.c_str()) != 0 && errno != ENOENT)
    throw RuntimeError("cannot write '" + final_.string() + "': cannot replace '" +
                       staging_.string() + "': " + std::strerror(errno));
  const int fd =
      ::open(staging_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw RuntimeError("cannot write '" + final_.string() + "': cannot create '" +
                       staging_.string() + "': " + std::strerror(errno));
  return fd;
}

void StagedFile::create_for_library() const {
  ::close(create());
}

void StagedFile::commit() {
  if (staging_.empty() || !std::filesystem::exists(staging_)) return;
  std::filesystem::rename(staging_, final_);
  log().debug("wrote {}", final_.string());
}

std::string StagedFile::failure(const std::string& why) const {
  return "cannot write '" + final_.string() + "' (" + why + "); what was written is left in '" +
         staging_.string() + "'";
}

}  // namespace hf::nodes
