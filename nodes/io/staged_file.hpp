// A file that appears under its final name only when complete: writers write to
// "<stem>.partial<ext>" and rename on close, so an interrupted or failed run never leaves a
// half-written output under the real name (the extension is kept so OpenCV picks the format).
#pragma once

#include <filesystem>

namespace hf::nodes {

class StagedFile {
 public:
  StagedFile() = default;
  explicit StagedFile(std::filesystem::path final_path);
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Moves the staged file to its final name (replacing an older one); no-op if nothing was staged.
  void commit();

 private:
  std::filesystem::path final_, staging_;
};

}  // namespace hf::nodes
