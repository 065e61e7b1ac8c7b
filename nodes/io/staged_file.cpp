#include "nodes/io/staged_file.hpp"

namespace hf::nodes {

StagedFile::StagedFile(std::filesystem::path final_path) : final_(std::move(final_path)) {
  staging_ = final_;
  staging_.replace_filename(final_.stem().string() + ".partial" + final_.extension().string());
}

void StagedFile::commit() {
  if (staging_.empty() || !std::filesystem::exists(staging_)) return;
  std::filesystem::rename(staging_, final_);
}

}  // namespace hf::nodes
