// The shared fixture of the hostile-input tests (issue 25): the CLI binary run through a shell
// with a kill timeout, in a fresh temp folder per test.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace hf::test {

namespace fs = std::filesystem;

inline const std::string kBin = std::string(HANDFLOW_BINARY_DIR) + "/handflow";

struct Result {
  int code;  // the exit status; 128 + N when the process died of signal N
  std::string out;
  bool crashed() const { return code > 128; }
};

// Runs a shell command, stdout and stderr together; killed after 20 s, so a hang fails the test
// (exit 137) instead of blocking it.
inline Result sh(const std::string& cmd) {
  FILE* p = popen(("timeout -s KILL 20 sh -c '" + cmd + "' 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("handflow-hostile-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // The CLI with `args` (a shell fragment without single quotes), run in the temp dir.
  Result run(const std::string& args) {
    return sh("cd " + dir_.string() + " && " + kBin + " " + args);
  }
  // Every file and folder under the test folder except those under `except` (the run's --out),
  // with its size and modification time: equal before and after a run = nothing outside --out
  // changed.
  std::map<std::string, std::string> outside(const fs::path& except) const {
    std::map<std::string, std::string> seen;
    const fs::path skip = dir_ / except;
    for (auto it = fs::recursive_directory_iterator(dir_); it != fs::recursive_directory_iterator();
         ++it) {
      if (it->path() == skip) {
        it.disable_recursion_pending();
        continue;
      }
      const auto st = it->symlink_status();
      std::string what = std::to_string(static_cast<int>(st.type()));
      if (fs::is_regular_file(st))
        what += " " + std::to_string(fs::file_size(it->path())) + " " +
                std::to_string(fs::last_write_time(it->path()).time_since_epoch().count());
      seen[it->path().string()] = what;
    }
    return seen;
  }
  fs::path dir_;
};

}  // namespace hf::test
