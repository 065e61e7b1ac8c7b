// Calibration files from the probe of issue 25, replayed through the `handflow` binary: NaN, Inf
// and zero matrices, integer matrices (dt: u), a Q or P1 of the wrong size (a 1x1 Q was read
// past its end as a 4x4), distortion of a length OpenCV has no model for, a rotation that is
// none, a truncated file, a FIFO. Before, the run "succeeded" with empty or all-null poses; now
// each consumer refuses the file when it opens: exit 1, a message naming the node, the file and
// the matrix, and nothing written outside --out.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/e2e/cli_support.hpp"
#include "tests/hostile/hostile_support.hpp"

namespace {

namespace fs = std::filesystem;
using hf::e2e::read_text;
using hf::test::contains;
using hf::test::Hostile;
using hf::test::Result;

const std::string kStereo = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/ng2014_stereo_ar.yaml";
const std::string kScreen = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/egocentric_swipe.yaml";

// `text` with the matrix `key`'s block (from "key: !!opencv-matrix" to the end of its data)
// replaced by `block`.
std::string replace_matrix(const std::string& text, const std::string& key,
                           const std::string& block) {
  const std::regex m("(^|\n)" + key + ": !!opencv-matrix\n(   [^\n]*\n|       [^\n]*\n)*");
  std::smatch found;
  EXPECT_TRUE(std::regex_search(text, found, m)) << key;
  return found.prefix().str() + found[1].str() + block + found.suffix().str();
}

std::string matrix(const std::string& key, int rows, int cols, const std::string& dt,
                   const std::string& data) {
  return key + ": !!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: " + dt + "\n   data: [ " + data + " ]\n";
}

class Calibration : public Hostile {
 protected:
  // The synthetic rig's calibration as the stereo graph writes it (calibration_out).
  std::string good_rig() {
    const Result r = run("run " + kStereo + " --frames 1 --out rig");
    EXPECT_EQ(r.code, 0) << r.out;
    return read_text(dir_ / "rig" / "stereo_rig.yml");
  }
  // The stereo graph with the rectifier of the left view reading `file` (absolute: as given).
  Result run_stereo_with(const std::string& file) {
    return run("run " + kStereo +
               " --frames 1 --out o --set rect_left.calibration=" + (dir_ / file).string());
  }
};

TEST_F(Calibration, CorruptStereoMatricesAreRefusedNamingFileAndMatrix) {
  const std::string rig = good_rig();
  ASSERT_TRUE(contains(rig, "Q: !!opencv-matrix")) << rig;
  struct Case {
    std::string name, text, message;
  };
  const std::vector<Case> cases = {
      {"q1x1", replace_matrix(rig, "Q", matrix("Q", 1, 1, "d", "1.")),
       "matrix 'Q' must be 4x4, got 1x1"},
      {"q3x3",
       replace_matrix(rig, "Q", matrix("Q", 3, 3, "d", "1., 0., 0., 0., 1., 0., 0., 0., 1.")),
       "matrix 'Q' must be 4x4, got 3x3"},
      {"p1", replace_matrix(rig, "P1", matrix("P1", 1, 1, "d", "500.")),
       "matrix 'P1' must be 3x4, got 1x1"},
      {"nan",
       replace_matrix(rig, "M1",
                      matrix("M1", 3, 3, "d", ".Nan, 0., 320., 0., 560., 240., 0., 0., 1.")),
       "matrix 'M1' has a non-finite element at (0, 0)"},
      {"inf", replace_matrix(rig, "T", matrix("T", 3, 1, "d", "-60., .Inf, 0.")),
       "matrix 'T' has a non-finite element at (1, 0)"},
      {"zero",
       replace_matrix(rig, "M2", matrix("M2", 3, 3, "d", "0., 0., 0., 0., 0., 0., 0., 0., 0.")),
       "matrix 'M2' is no camera matrix: focal lengths fx = 0.000000, fy = 0.000000 must be > 0"},
      {"dt_u", replace_matrix(rig, "M1", matrix("M1", 3, 3, "u", "1, 0, 3, 0, 1, 2, 0, 0, 1")),
       "matrix 'M1' holds integers (dt must be d or f, floating point)"},
      {"d3", replace_matrix(rig, "D1", matrix("D1", 1, 3, "d", "0.1, 0.01, 0.")),
       "matrix 'D1' must be 1xN or Nx1 distortion coefficients with N one of 4, 5, 8, 12, 14, "
       "got 1x3"},
      {"rot",
       replace_matrix(rig, "R", matrix("R", 3, 3, "d", "2., 0., 0., 0., 1., 0., 0., 0., 1.")),
       "matrix 'R' is no rotation"},
      {"q_flat",
       replace_matrix(rig, "Q",
                      matrix("Q", 4, 4, "d",
                             "1., 0., 0., -320., 0., 1., 0., "
                             "-240., 0., 0., 0., 0., 0., 0., 0., 0.")),
       "matrix 'Q' is no disparity-to-depth matrix"},
      {"truncated", rig.substr(0, rig.find("P2: !!opencv-matrix") + 30),
       "matrix 'P2' is not a matrix (an opencv-matrix with rows, cols, dt and data)"},
      {"cut_at_matrix", rig.substr(0, rig.find("Q: !!opencv-matrix")),
       "lacks Q, which rectification and triangulation need"},
      {"not_yaml", "\x01\x02garbage{{{", "the top level is not a map of matrices"},
      {"empty", "", "the file is empty"},
      {"scalar", "%YAML:1.0\nM1: 5\n", "matrix 'M1' is not a matrix"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = c.name + ".yml";
    write(file, c.text);
    const auto before = outside("o");
    const Result r = run_stereo_with(file);
    EXPECT_FALSE(r.crashed()) << r.out;
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_TRUE(contains(r.out, "node 'rect_left' (stereo_rectify) cannot open: calibration '" +
                                    (dir_ / file).string() + "': "))
        << r.out;
    EXPECT_TRUE(contains(r.out, c.message)) << r.out;
    EXPECT_EQ(outside("o"), before) << "something outside --out changed";
  }
  // The untouched file still runs.
  write("good.yml", rig);
  const Result ok = run_stereo_with("good.yml");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

TEST_F(Calibration, AFifoOrFolderIsNoCalibration) {
  ASSERT_EQ(mkfifo((dir_ / "fifo.yml").c_str(), 0600), 0);
  fs::create_directories(dir_ / "folder.yml");
  for (const std::string f : {"fifo.yml", "folder.yml"}) {
    SCOPED_TRACE(f);
    const Result r = run_stereo_with(f);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_TRUE(contains(r.out, "calibration '" + (dir_ / f).string() + "': not a regular file"))
        << r.out;
  }
  const Result missing = run_stereo_with("missing.yml");
  EXPECT_EQ(missing.code, 1) << missing.out;
  EXPECT_TRUE(contains(missing.out, "missing.yml': cannot read: No such file or directory"))
      << missing.out;
}

// screen_pose reads a mono calibration (camera_matrix / distortion_coefficients, or M1 / D1).
TEST_F(Calibration, ScreenPoseChecksItsCameraMatrix) {
  const std::string k =
      matrix("camera_matrix", 3, 3, "d", "560., 0., 320., 0., 560., 240., 0., 0., 1.");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"%YAML:1.0\n" + matrix("camera_matrix", 2, 2, "d", "1., 0., 0., 1."),
       "matrix 'camera_matrix' must be 3x3, got 2x2"},
      {"%YAML:1.0\n" + k + matrix("distortion_coefficients", 1, 2, "d", "0.1, 0."),
       "matrix 'distortion_coefficients' must be 1xN or Nx1"},
      {"%YAML:1.0\n" +
           matrix("camera_matrix", 3, 3, "d", "560., 0., 320., 0., -1., 240., 0., 0., 1."),
       "focal lengths fx = 560.000000, fy = -1.000000 must be > 0"},
      {"%YAML:1.0\nrms: 0.3\n", "has no camera matrix (camera_matrix or M1)"},
  };
  int i = 0;
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(message);
    const std::string file = "mono" + std::to_string(i++) + ".yml";
    write(file, text);
    const auto before = outside("o");
    const Result r = run("run " + kScreen +
                         " --frames 1 --out o --set pose.calibration=" + (dir_ / file).string());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_TRUE(contains(r.out, "node 'pose' (screen_pose) cannot open:")) << r.out;
    EXPECT_TRUE(contains(r.out, message)) << r.out;
    EXPECT_EQ(outside("o"), before);
  }
  write("mono.yml",
        "%YAML:1.0\n" + k + matrix("distortion_coefficients", 1, 5, "d", "0., 0., 0., 0., 0."));
  const Result ok = run("run " + kScreen + " --frames 1 --out ok --set pose.calibration=" +
                        (dir_ / "mono.yml").string());
  EXPECT_EQ(ok.code, 0) << ok.out;
}

}  // namespace
