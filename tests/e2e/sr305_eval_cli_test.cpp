// `handflow eval graphs/lack2014_hand_pose.sr305.yaml` on bad input: a frame without a label, and
// the data folder missing (skipped on a developer machine, a failure under CI=true).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace {

const std::string kBin = std::string(HANDFLOW_BINARY_DIR) + "/handflow";

struct Result {
  int code;
  std::string out;
};

// The CLI from the source folder (the graph's relative paths), stdout and stderr together.
Result eval_sr305(const std::string& env) {
  const std::string cmd = "cd '" + std::string(HANDFLOW_SOURCE_DIR) + "' && " + env + " " + kBin +
                          " eval graphs/lack2014_hand_pose.sr305.yaml 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class Sr305EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("hf-sr305-cli-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "hands" / "depth-sr305" / "seq");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(Sr305EvalCli, AFrameWithoutALabelIsAnError) {
  const cv::Mat d(480, 640, CV_16UC1, cv::Scalar(6000));
  for (const char* n : {"0.png", "20.png"})
    cv::imwrite((dir_ / "hands" / "depth-sr305" / "seq" / n).string(), d);
  std::ofstream(dir_ / "labels.json") << R"({"frames": {"seq/0.png": {}}})";
  const Result r = eval_sr305("HANDFLOW_DATA='" + dir_.string() + "' HANDFLOW_SR305_LABELS='" +
                              (dir_ / "labels.json").string() + "' CI=");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("'seq/20.png' has no label"), std::string::npos) << r.out;
}

TEST_F(Sr305EvalCli, MissingDataIsSkippedButFailsInCi) {
  const std::string env = "HANDFLOW_DATA='" + (dir_ / "none").string() + "'";
  const Result dev = eval_sr305(env + " CI=");
  EXPECT_EQ(dev.code, 0) << dev.out;
  EXPECT_NE(dev.out.find("skipped"), std::string::npos) << dev.out;
  const Result ci = eval_sr305(env + " CI=true");
  EXPECT_EQ(ci.code, 1) << ci.out;
  EXPECT_NE(ci.out.find("real data missing in CI"), std::string::npos) << ci.out;
}

}  // namespace
