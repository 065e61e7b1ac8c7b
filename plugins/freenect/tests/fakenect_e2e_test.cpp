// The freenect plugin end to end through libfreenect's fakenect replay library: a synthetic
// sequence written by `handflow render-dataset rgbd ... --format fakenect` is played into
// kinect_source (raw 11-bit depth -> mm in the plugin) and the Lack chain's palm centres are
// compared with a dataset_source run of the same frames; and the CLI's errors for a missing or
// corrupt recording and for no device.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kHandflow = std::string(HANDFLOW_BINARY_DIR) + "/handflow";
const std::string kGraph =
    std::string(HANDFLOW_SOURCE_DIR) + "/plugins/freenect/tests/lack_palm.kinect.yaml";
constexpr int kFrames = 90;

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result run(const std::string& cmd) {
  Result r{0, ""};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, "popen failed"};
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string fakenect_env(const fs::path& dump) {
  return "HANDFLOW_BUILD_DIR=" + std::string(HANDFLOW_BINARY_DIR) +
         " LD_LIBRARY_PATH=" + std::string(HANDFLOW_FAKENECT_DIR) +
         " FAKENECT_PATH=" + dump.string() + " ";
}

struct Palm {
  double x, y, depth_mm;
};

// frame (round(t * 30)) -> palm centre and depth; frames without a palm are absent.
std::map<long, Palm> palm_centres(const fs::path& jsonl) {
  std::map<long, Palm> out;
  std::ifstream in(jsonl);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    const auto& v = j.at("value");
    if (v.is_null() || !v.contains("center")) continue;
    out[std::lround(j.at("t").get<double>() * 30)] = {
        v["center"][0].get<double>(), v["center"][1].get<double>(), v["depth_mm"].get<double>()};
  }
  return out;
}

class FakenectTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = fs::temp_directory_path() / ("handflow_fakenect_" + std::to_string(getpid()));
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
    const std::string args = " rgbd occlusion_1 ";
    const std::string n = " --frames " + std::to_string(kFrames);
    png_ok_ = run(kHandflow + " render-dataset" + args + (tmp_ / "png").string() + n).code == 0;
    dump_ok_ = run(kHandflow + " render-dataset" + args + (tmp_ / "fakenect").string() + n +
                   " --format fakenect")
                   .code == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(tmp_); }
  static inline fs::path tmp_;
  static inline bool png_ok_ = false, dump_ok_ = false;
};

TEST_F(FakenectTest, DumpHasIndexFramesAndAccelerometer) {
  ASSERT_TRUE(dump_ok_);
  std::ifstream index(tmp_ / "fakenect" / "INDEX.txt");
  std::string line;
  int r = 0, d = 0, a = 0;
  while (std::getline(index, line)) {
    ASSERT_TRUE(fs::exists(tmp_ / "fakenect" / line)) << line;
    (line[0] == 'r' ? r : line[0] == 'd' ? d : a) += 1;
  }
  EXPECT_EQ(r, kFrames);
  EXPECT_EQ(d, kFrames);
  EXPECT_EQ(a, kFrames);
}

TEST_F(FakenectTest, PalmCentreAgreesWithDatasetSource) {
  ASSERT_TRUE(png_ok_ && dump_ok_);
  const Result kin = run(fakenect_env(tmp_ / "fakenect") + kHandflow + " run " + kGraph +
                         " --out " + (tmp_ / "out_kinect").string());
  ASSERT_EQ(kin.code, 0) << kin.output;
  const Result ds =
      run("HANDFLOW_BUILD_DIR=" + std::string(HANDFLOW_BINARY_DIR) + " " + kHandflow + " run " +
          kGraph + " --swap camera=dataset_source --set camera.dir=" + (tmp_ / "png").string() +
          " --out " + (tmp_ / "out_dataset").string());
  ASSERT_EQ(ds.code, 0) << ds.output;
  const auto k = palm_centres(tmp_ / "out_kinect" / "palm.jsonl");
  const auto s = palm_centres(tmp_ / "out_dataset" / "palm.jsonl");
  ASSERT_GE(s.size(), kFrames * 3 / 4) << "the dataset run found too few palms";
  int within = 0;
  double worst = 0, worst_mm = 0;
  for (const auto& [frame, c] : s) {
    const auto it = k.find(frame);
    if (it == k.end()) continue;
    const double e = std::hypot(it->second.x - c.x, it->second.y - c.y);
    worst = std::max(worst, e);
    // The depth went mm -> raw 11-bit -> mm: within a raw step (~1.6 mm at 750 mm) plus rounding.
    if (e <= 2.0) worst_mm = std::max(worst_mm, std::abs(it->second.depth_mm - c.depth_mm));
    within += e <= 2.0;
  }
  const double share = 100.0 * within / static_cast<double>(s.size());
  std::printf(
      "fakenect vs dataset_source: palm centre within 2 px in %d of %zu frames (%.1f%%), "
      "worst %.2f px, palm depth within %.1f mm; kinect run found %zu palms\n",
      within, s.size(), share, worst, worst_mm, k.size());
  EXPECT_GE(share, 95.0);
  EXPECT_LE(worst_mm, 2.5);
}

// The colour and depth images kinect_source emits are the rendered ones: BGR as the PNGs (the
// recording holds RGB), depth in mm within a raw step of the PNG depth.
TEST_F(FakenectTest, ImagesAreTheRenderedFrames) {
  ASSERT_TRUE(png_ok_ && dump_ok_);
  const fs::path graph = tmp_ / "images.yaml";
  std::ofstream(graph) << "graph: kinect_images\nplugins: [\"" << HANDFLOW_PLUGIN_DIR
                       << "/freenect.so\"]\nnodes:\n  - id: camera\n    type: kinect_source\n"
                       << "    overflow: block\n  - id: c\n    type: image_writer\n"
                       << "    inputs: { image: camera.color }\n    params: { path: "
                          "\"color/%06d.png\" }\n  - id: d\n    type: image_writer\n"
                       << "    inputs: { image: camera.depth }\n    params: { path: "
                          "\"depth/%06d.png\" }\n";
  const Result r = run(fakenect_env(tmp_ / "fakenect") + kHandflow + " run " + graph.string() +
                       " --frames 5 --out " + (tmp_ / "out_images").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"000000.png", "000004.png"}) {
    const cv::Mat c =
        cv::imread((tmp_ / "out_images" / "color" / f).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat c0 = cv::imread((tmp_ / "png" / "color" / f).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(c.empty() || c0.empty()) << f;
    EXPECT_EQ(cv::norm(c, c0, cv::NORM_INF), 0) << f;
    const cv::Mat d =
        cv::imread((tmp_ / "out_images" / "depth" / f).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat d0 = cv::imread((tmp_ / "png" / "depth" / f).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(d.type(), CV_16UC1) << f;
    cv::Mat valid = (d0 > 400) & (d0 < 1500), diff;
    cv::absdiff(d, d0, diff);
    double worst = 0;
    cv::minMaxLoc(diff, nullptr, &worst, nullptr, nullptr, valid);
    EXPECT_LE(worst, 3.0) << f;                      // half a raw step is <= 2.6 mm below 1.5 m
    EXPECT_GT(cv::countNonZero(valid), 50000) << f;  // the hand, arm and desk: ~90,000 px
  }
}

// Ctrl-C in the middle of a paced recording: the source sees the stop between two 10 ms event
// pumps (fakenect sleeps up to a frame period inside one), the run drains and exits 130.
TEST_F(FakenectTest, CtrlCStopsTheRunWithin100Ms) {
  ASSERT_TRUE(dump_ok_);
  const Result r = run(fakenect_env(tmp_ / "fakenect") + "sh -c '" + kHandflow + " run " + kGraph +
                       " --out " + (tmp_ / "out_sigint").string() +
                       " & pid=$!; sleep 1.5; a=$(date +%s%N); kill -INT $pid; wait $pid; "
                       "echo rc=$?; b=$(date +%s%N); echo stop_ns=$((b - a))'");
  ASSERT_NE(r.output.find("rc=130"), std::string::npos) << r.output;
  const auto at = r.output.find("stop_ns=");
  ASSERT_NE(at, std::string::npos) << r.output;
  const double ms = std::atof(r.output.c_str() + at + 8) / 1e6;
  std::printf("SIGINT to exit: %.1f ms\n", ms);
  EXPECT_LT(ms, 100.0) << r.output;
}

TEST_F(FakenectTest, MissingRecordingIsAnErrorNamingIt) {
  const fs::path missing = tmp_ / "no_such_recording";
  const Result r = run(fakenect_env(missing) + kHandflow + " run " + kGraph + " --out " +
                       (tmp_ / "out_missing").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(missing.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no such folder"), std::string::npos) << r.output;
}

TEST_F(FakenectTest, CorruptRecordingIsAnErrorNamingTheFile) {
  ASSERT_TRUE(dump_ok_);
  const fs::path bad = tmp_ / "corrupt";
  fs::copy(tmp_ / "fakenect", bad);
  std::ifstream index(bad / "INDEX.txt");
  std::string first_depth, line;
  while (std::getline(index, line))
    if (line[0] == 'd' && first_depth.empty()) first_depth = line;
  fs::resize_file(bad / first_depth, 1000);  // a truncated depth frame
  const Result r = run(fakenect_env(bad) + kHandflow + " run " + kGraph + " --out " +
                       (tmp_ / "out_corrupt").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(first_depth), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("too short"), std::string::npos) << r.output;
  fs::remove(bad / first_depth);
  const Result m = run(fakenect_env(bad) + kHandflow + " run " + kGraph + " --out " +
                       (tmp_ / "out_corrupt").string());
  EXPECT_NE(m.code, 0);
  EXPECT_NE(m.output.find(first_depth + "': file missing"), std::string::npos) << m.output;
}

// fakenect aborts on an assertion for registered depth: the node refuses it first.
TEST_F(FakenectTest, RegisteredDepthUnderFakenectIsAnError) {
  ASSERT_TRUE(dump_ok_);
  const Result r = run(fakenect_env(tmp_ / "fakenect") + kHandflow + " run " + kGraph +
                       " --set camera.depth=registered --out " + (tmp_ / "out_reg").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("depth: registered is not available under fakenect"), std::string::npos)
      << r.output;
}

// The real libfreenect on a machine without a Kinect (CI): a clear error, not a hang or a crash.
TEST_F(FakenectTest, NoDeviceIsAnError) {
  const Result r = run("HANDFLOW_BUILD_DIR=" + std::string(HANDFLOW_BINARY_DIR) + " " + kHandflow +
                       " run " + kGraph + " --out " + (tmp_ / "out_nodevice").string());
  EXPECT_NE(r.code, 0);
  const bool named = r.output.find("no Kinect found") != std::string::npos ||
                     r.output.find("cannot initialise libfreenect") != std::string::npos;
  EXPECT_TRUE(named) << r.output;
  EXPECT_NE(r.output.find("camera"), std::string::npos) << r.output;
}

TEST_F(FakenectTest, FakenectFormatIsForRgbdOnly) {
  const Result r = run(kHandflow + " render-dataset stereo palm_pose " + (tmp_ / "st").string() +
                       " --frames 2 --format fakenect");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--format fakenect records an RGB-D sensor"), std::string::npos)
      << r.output;
}

}  // namespace
