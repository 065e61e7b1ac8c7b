// Every file in graphs/ (globbed, not listed), through the binary: `handflow validate` accepts
// it, and `handflow run` runs it for a few frames with each writer's output checked. Graphs on
// synthetic input always run; graphs reading the real data folder run when it is there (skip
// without it, failure under CI=true); graphs loading the MediaPipe plugin need it built (a
// failure under CI=true, where a missing XNNPACK is already a configure error).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <map>
#include <memory>
#include <opencv2/videoio.hpp>
#include <regex>
#include <set>
#include <thread>

#include "core/data.hpp"
#include "tests/common/mjpeg_server.hpp"
#include "tests/common/test_data.hpp"
#include "tests/e2e/cli_support.hpp"

namespace hf::e2e {
namespace {

namespace fs = std::filesystem;

const fs::path kGraphDir = fs::path(HANDFLOW_SOURCE_DIR) / "graphs";

std::vector<std::string> graph_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kGraphDir))
    if (e.path().extension() == ".yaml") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The parts of the data folder a graph names, as `${HANDFLOW_DATA:-../shared/data}/<sub>`.
std::vector<std::string> data_paths(const std::string& text) {
  static const std::regex ref(R"(\$\{HANDFLOW_DATA:-[^}]*\}/([^"' ,}]+))");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), ref); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1]);
  return out;
}

// How many files each data path a graph names must give (the data README's counts): a glob its
// matches, a folder its files, a file 1, OpenCV's stereo list the 26 images it names. A graph
// naming a path not listed here fails until its count is added.
const std::map<std::string, int> kDataCounts = {
    {"esp32-cam/calibration/*.jpg", 50},      {"esp32-cam/screen-frames/*.jpg", 8},
    {"hands/depth-sr305/20210326-230536", 8}, {"hands/egogestar/testvideo_left_1.mp4", 1},
    {"opencv-samples/stereo_calib.xml", 26},  {"hands/finger-count/epsrc/5/*.jpg", 40},
    {"hands/skin-masks/rgb/*.jpg", 30},       {"hands/skin-masks/det/*.txt", 30},
};

// The files the data folder holds for `sub`.
int data_files(const std::string& sub) {
  const fs::path p = fs::absolute(hf::data_dir()) / sub;
  if (sub.find('*') != std::string::npos) {
    if (!fs::is_directory(p.parent_path())) return 0;
    int n = 0;
    for (const auto& e : fs::directory_iterator(p.parent_path()))
      n += e.path().extension() == p.extension();
    return n;
  }
  if (fs::is_directory(p))
    return static_cast<int>(std::distance(fs::directory_iterator(p), fs::directory_iterator()));
  if (!fs::exists(p)) return 0;
  if (p.extension() == ".xml") {  // an image list: the images it names
    const std::string text = read_text(p);
    static const std::regex name(R"(([\w.-]+\.(jpg|png)))");
    int n = 0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), name);
         it != std::sregex_iterator(); ++it)
      n += fs::exists(p.parent_path() / (*it)[1].str());
    return n;
  }
  return 1;
}

// Frames each graph runs for: 3, except where the graph's own logic needs more (the mono
// calibration gates out some views and needs 3 usable ones).
int frames_for(const std::string& file) {
  return file == "calibrate_mono.yaml" ? 8 : 3;
}

class GraphFile : public ::testing::TestWithParam<std::string> {};

TEST(GraphFiles, TheFolderHoldsTheDocumentedSystems) {
  const auto files = graph_files();
  // The three systems of the README and their calibration graphs at least: the glob is not empty.
  for (const char* f : {"lack2014_hand_pose.yaml", "ng2014_stereo_ar.yaml", "egocentric_swipe.yaml",
                        "calibrate_mono.yaml", "calibrate_stereo.yaml"})
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
  EXPECT_GE(files.size(), 19u);
}

// Each file has its own `graph:` name (the default output folder out/<graph>/: two files of one
// name would overwrite each other's outputs), and a variant scored by its base graph's
// evaluation says so with `evaluation:`, naming a graph that exists.
TEST(GraphFiles, EveryGraphHasItsOwnNameAndEvaluationsNameAGraph) {
  std::map<std::string, std::string> by_name;
  std::set<std::string> names;
  for (const auto& f : graph_files())
    names.insert(YAML::LoadFile((kGraphDir / f).string())["graph"].as<std::string>());
  for (const auto& f : graph_files()) {
    const YAML::Node g = YAML::LoadFile((kGraphDir / f).string());
    const std::string name = g["graph"].as<std::string>();
    const auto [it, fresh] = by_name.emplace(name, f);
    EXPECT_TRUE(fresh) << f << " and " << it->second << " are both graph '" << name << "'";
    if (g["evaluation"])
      EXPECT_TRUE(names.count(g["evaluation"].as<std::string>()))
          << f << ": evaluation '" << g["evaluation"].as<std::string>() << "' is no graph's name";
  }
}

TEST_P(GraphFile, ValidatesAndRunsAFewFrames) {
  const std::string file = GetParam();
  const fs::path graph = kGraphDir / file;
  const std::string text = read_text(graph);
  const YAML::Node yaml = YAML::Load(text);
  const std::string name = yaml["graph"].as<std::string>();
  const fs::path dir = fresh_test_dir("handflow-graph");
  const std::string env = "HANDFLOW_BUILD_DIR='" + std::string(HANDFLOW_BINARY_DIR) +
                          "' HANDFLOW_DATA='" + fs::absolute(hf::data_dir()).string() + "' ";

  // Validation needs neither data nor frames: every graph file must pass it.
  Result r = sh("cd '" + std::string(HANDFLOW_SOURCE_DIR) + "' && " + env + kBin + " validate '" +
                graph.string() + "'");
  if (text.find("mediapipe_hands.so") != std::string::npos &&
      !fs::exists(fs::path(HANDFLOW_PLUGIN_DIR) / "mediapipe_hands.so")) {
    if (hf::in_ci()) FAIL() << file << " needs the MediaPipe plugin, which is not built";
    GTEST_SKIP() << file << ": the MediaPipe plugin is not built (no XNNPACK)";
  }
  if (text.find("dds.so") != std::string::npos &&
      !fs::exists(fs::path(HANDFLOW_PLUGIN_DIR) / "dds.so")) {
    if (hf::in_ci()) FAIL() << file << " needs the dds plugin, which is not built";
    GTEST_SKIP() << file << ": the dds plugin is not built (no Cyclone DDS)";
  }
  if (text.find("freenect.so") != std::string::npos &&
      !fs::exists(fs::path(HANDFLOW_PLUGIN_DIR) / "freenect.so")) {
    if (hf::in_ci()) FAIL() << file << " needs the freenect plugin, which is not built";
    GTEST_SKIP() << file << ": the freenect plugin is not built (no libfreenect)";
  }
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("graph '" + name + "' is valid"), std::string::npos) << r.out;

  for (const auto& sub : data_paths(text)) {
    const auto want = kDataCounts.find(sub);
    ASSERT_NE(want, kDataCounts.end()) << file << " reads " << sub << ": add its count";
    HF_REQUIRE_COUNT(data_files(sub), want->second, file + " input files of " + sub);
  }

  // Run from a folder of its own, so a relative input path (the dataset graph's
  // out/ng2014_palm_pose) is prepared there rather than in the project.
  std::string cwd = HANDFLOW_SOURCE_DIR;
  for (const auto& n : yaml["nodes"])
    if (n["type"].as<std::string>() == "dataset_source") {
      const std::string in = n["params"]["dir"].as<std::string>();
      ASSERT_TRUE(fs::path(in).is_relative()) << file << ": " << in;
      ASSERT_NE(in.find("ng2014"), std::string::npos) << "which sensor renders " << in << "?";
      cwd = (dir / "cwd").string();
      fs::create_directories(cwd);
      const Result rd = run("render-dataset stereo palm_pose '" + in + "' --frames 4", cwd);
      ASSERT_EQ(rd.code, 0) << rd.out;
    }
  // A live camera graph (its URL from HANDFLOW_CAMERA_URL) runs on a local MJPEG stream of a
  // real clip, served as the ESP32 camera serves it.
  std::unique_ptr<hf::test::MjpegServer> camera;
  std::string live, env_extra;
  if (text.find("HANDFLOW_CAMERA_URL") != std::string::npos) {
    HF_REQUIRE_DATA(clip, "hands/egogestar/testvideo_left_1.mp4");
    camera = std::make_unique<hf::test::MjpegServer>(
        hf::test::MjpegServer::jpegs_of(clip.string(), 30), 30);
    live = " --set camera.uri=" + camera->url();
  }
  // A Kinect graph plays a fakenect recording of the synthetic world through the fakenect
  // replay library.
  if (text.find("freenect.so") != std::string::npos) {
    const fs::path dump = dir / "fakenect";
    const Result rd =
        run("render-dataset rgbd occlusion_1 '" + dump.string() + "' --frames 8 --format fakenect",
            cwd);
    ASSERT_EQ(rd.code, 0) << rd.out;
    env_extra = "LD_LIBRARY_PATH='" + std::string(HANDFLOW_FAKENECT_DIR) + "' FAKENECT_PATH='" +
                dump.string() + "' ";
  }
  const int frames = frames_for(file);
  const fs::path out = dir / "out";
  // A split graph (plugins/dds) runs beside its other half, on the loopback interface and a
  // domain of this test's own: the camera writes the rig at open, into the folder the rest
  // reads it from (../ng2014_stereo_ar_dds_camera/ next to the rest's output folder).
  const bool dds_camera = file.find(".dds_camera.") != std::string::npos;
  const bool dds_rest = file.find(".dds_rest.") != std::string::npos;
  if (dds_camera || dds_rest) {
    env_extra += "CYCLONEDDS_URI='file://" + std::string(HANDFLOW_SOURCE_DIR) +
                 "/plugins/dds/cyclonedds_loopback.xml' ROS_DOMAIN_ID=" +
                 std::to_string(1 + getpid() % 229) + " ";
    std::string partner = file, partner_out, partner_wait;
    if (dds_camera) {  // the rest starts once the camera (the graph under test) wrote the rig
      partner_wait = "for i in $(seq 600); do [ -s '" + (out / "stereo_rig.yml").string() +
                     "' ] && break; sleep 0.1; done; ";
      partner.replace(partner.find(".dds_camera."), 12, ".dds_rest.");
      fs::create_directories(dir / "partner");
      fs::create_directory_symlink(out, dir / "partner" / "ng2014_stereo_ar_dds_camera");
      partner_out = (dir / "partner" / "rest").string();
    } else {
      partner.replace(partner.find(".dds_rest."), 10, ".dds_camera.");
      partner_out = (dir / "ng2014_stereo_ar_dds_camera").string();
    }
    sh("(" + partner_wait + "cd '" + cwd + "' && " + env + env_extra + kBin + " run '" +
       (kGraphDir / partner).string() + "' --frames " + std::to_string(frames) + " --out '" +
       partner_out + "'; echo $? > '" + (dir / "partner.rc").string() + "') > '" +
       (dir / "partner.log").string() + "' 2>&1 &");
    if (dds_rest)  // the rig first
      for (int i = 0; i < 1500 && !fs::exists(fs::path(partner_out) / "stereo_rig.yml"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r = sh("cd '" + cwd + "' && " + env + env_extra + kBin + " run '" + graph.string() +
         "' --frames " + std::to_string(frames) + " --out '" + out.string() + "'" + live);
  ASSERT_EQ(r.code, 0) << r.out;
  if (dds_camera || dds_rest) {  // the other half ended well too
    for (int i = 0; i < 3000 && !fs::exists(dir / "partner.rc"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(read_text(dir / "partner.rc"), "0\n") << read_text(dir / "partner.log");
  }
  // A graph whose swipe detector asks for a flush frame reports it beside the N frames.
  const std::string said = "graph '" + name + "': ";
  const auto at = r.out.find(said);
  ASSERT_NE(at, std::string::npos) << r.out;
  const int reported = std::atoi(r.out.c_str() + at + said.size());
  EXPECT_GE(reported, frames) << r.out;
  EXPECT_LE(reported, frames + 1) << r.out;

  // Each writer wrote what it names: a video of every frame, one JSON line per frame (writers
  // that skip empty packets may write none), image files, the calibration file.
  int outputs = 0;
  for (const auto& n : yaml["nodes"]) {
    const std::string type = n["type"].as<std::string>(), id = n["id"].as<std::string>();
    const YAML::Node p = n["params"];
    if (!p || !p["path"]) continue;
    const fs::path path = out / p["path"].as<std::string>();
    if (type == "video_writer") {
      ++outputs;
      cv::VideoCapture cap(path.string());
      ASSERT_TRUE(cap.isOpened()) << file << ": " << id << " wrote no " << path;
      EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_COUNT), frames) << file << ": " << id;
    } else if (type == "jsonl_writer") {
      if (p["skip_empty"] && p["skip_empty"].as<bool>()) continue;
      ++outputs;
      ASSERT_TRUE(fs::exists(path)) << file << ": " << id << " wrote no " << path;
      EXPECT_EQ(count_lines(path), frames) << file << ": " << id;
    } else if (type == "image_writer") {
      ++outputs;
      const fs::path folder = path.parent_path();
      ASSERT_TRUE(fs::is_directory(folder)) << file << ": " << id << " wrote no " << folder;
      EXPECT_FALSE(fs::is_empty(folder)) << file << ": " << id;
    } else if (type == "calibrate_camera") {
      ++outputs;
      EXPECT_TRUE(fs::exists(path)) << file << ": " << id << " wrote no " << path;
    }
  }
  RecordProperty("outputs_checked", outputs);
  fs::remove_all(dir);
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param.substr(0, info.param.size() - 5);  // without ".yaml"
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Graphs, GraphFile, ::testing::ValuesIn(graph_files()), test_name);

}  // namespace
}  // namespace hf::e2e
