// A file that appears under its final name only when complete: writers write to
// "<stem>.partial<ext>" and rename on close, so an interrupted or failed run never leaves a
// half-written output under the real name (the extension is kept so OpenCV picks the format).
//
// The staging file is created afresh by create(): whatever is at its name (a partial file of an
// earlier run, or a symlink someone planted there) is removed, and the new file is opened with
// O_CREAT | O_EXCL | O_NOFOLLOW, so a writer never writes through a link into another file.
// Writers that let a library open the file by name (cv::imwrite, cv::VideoWriter) create it
// first and hand the library a path that is then their own regular file. commit() renames it
// (rename replaces a link at the final name, it does not follow it). A writer that finds its
// output incomplete (a failed or short write, disk full) does not commit: the .partial file stays
// and the run fails naming it.
#pragma once

#include <filesystem>
#include <string>

namespace hf::nodes {

class StagedFile {
 public:
  StagedFile() = default;
  explicit StagedFile(std::filesystem::path final_path);
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Creates the staging file as described above; returns its open descriptor (the caller
  // closes it). Throws RuntimeError naming the file when it cannot.
  int create() const;
  // create() and close the descriptor: for libraries that open the file by name.
  void create_for_library() const;
  // Moves the staged file to its final name (replacing an older one); no-op if nothing was staged.
  void commit();
  // The message of a writer that did not commit: "cannot write 'F' (why); what was written is
  // left in 'F.partial'".
  std::string failure(const std::string& why) const;

 private:
  std::filesystem::path final_, staging_;
};

}  // namespace hf::nodes
