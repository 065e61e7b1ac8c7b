// The `handflow` commands beyond run/validate errors, through the binary: eval (its table, the
// MISSED marking, --json, exit codes), render-dataset, synth-realism, validate's success path,
// run --profile and --threads, nodes --out, and a --swap whose effect shows in the output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include <nlohmann/json.hpp>

#include <opencv2/core/version.hpp>
#include <regex>

#include "core/data.hpp"
#include "core/plugin.hpp"
#include "tests/common/test_data.hpp"
#include "tests/e2e/cli_support.hpp"

namespace hf::e2e {
namespace {

namespace fs = std::filesystem;

const std::string kSource = HANDFLOW_SOURCE_DIR;

class CliCommands : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fresh_test_dir("handflow-cmd"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// One row of the eval table: "name value [target status] [(note)]".
struct Row {
  std::string value, target, status;
};
std::map<std::string, Row> eval_table(const std::string& out) {
  std::map<std::string, Row> rows;
  std::istringstream in(out);
  bool header = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("metric ", 0) == 0) {
      header = true;
      continue;
    }
    if (!header || line.empty()) continue;
    std::istringstream ls(line);
    std::string name, value, op, x, status;
    ls >> name >> value >> op;
    // Progress lines on stderr ("ng2014: palm_pose") are interleaved: a row has a metric name
    // (stage.what) and a number or nan as its value.
    char* end = nullptr;
    std::strtod(value.c_str(), &end);
    if (name.find('.') == std::string::npos || name.back() == ':' || value.empty() || *end)
      continue;
    Row r{value, "", ""};
    if (op == "<=" || op == ">=" || op == "==") {
      ls >> x >> status;
      r.target = op + " " + x;
      r.status = status;
    }
    rows[name] = r;
  }
  return rows;
}

// The target as the README states it, judged here (not by the evaluator's own `meets`).
bool meets_target(double v, const std::string& target) {
  const double x = std::stod(target.substr(3));
  if (target.rfind("<=", 0) == 0) return v <= x;
  if (target.rfind(">=", 0) == 0) return v >= x;
  return v == x;
}

// A short synthetic run (--quick: 150 stereo frames, 30 each of no_hand and distractors): every
// metric is in the table and in the JSON with the same value, and ok/MISSED follows the target.
TEST_F(CliCommands, EvalQuickPrintsTableAndJsonThatAgree) {
  const Result r =
      run("eval graphs/ng2014_stereo_ar.yaml --quick --json " + path("m.json"), kSource);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = eval_table(r.out);
  const auto j = nlohmann::json::parse(read_text(path("m.json")));
  EXPECT_EQ(j["graph"], "ng2014_stereo_ar");
  ASSERT_EQ(j["metrics"].size(), rows.size()) << r.out;
  for (const char* k : {"cube_reprojection_error_px.median", "detection_rate.palm_pose",
                        "false_hand_rate.no_hand", "pose_rotation_error_deg.median"})
    EXPECT_TRUE(rows.count(k)) << k << "\n" << r.out;
  int judged = 0;
  for (const auto& [name, row] : rows) {
    ASSERT_TRUE(j["metrics"].contains(name)) << name;
    if (row.value == "nan") {  // no value (a scene where nothing was detected): null, missed
      EXPECT_TRUE(j["metrics"][name].is_null()) << name << ": " << j["metrics"][name];
      if (!row.target.empty()) EXPECT_EQ(row.status, "MISSED") << name;
      continue;
    }
    ASSERT_TRUE(j["metrics"][name].is_number()) << name << ": " << j["metrics"][name];
    const double v = j["metrics"][name].get<double>();
    EXPECT_NEAR(v, std::stod(row.value), 5e-5) << name;
    if (row.target.empty()) continue;
    ++judged;
    EXPECT_EQ(row.status, meets_target(v, row.target) ? "ok" : "MISSED") << name << " " << v;
  }
  EXPECT_GE(judged, 5);
  // The default scene: the hand is found on nearly every frame, never on the no-hand sequence.
  EXPECT_GT(j["metrics"]["detection_rate.palm_pose"].get<double>(), 0.9);
  EXPECT_EQ(j["metrics"]["false_hand_rate.no_hand"].get<double>(), 0.0);
}

// A skin box that holds no skin (Cr 172-173, no adaptation): no pose on any frame, so the pose
// metrics are MISSED and have no value (null in the JSON); the evaluation itself succeeds.
TEST_F(CliCommands, EvalMarksMissedTargetsAndWritesNullForNoValue) {
  const Result r =
      run("eval graphs/ng2014_stereo_ar.yaml --quick --set skin_left.cr_min=172 "
          "--set skin_left.adapt=false --json " +
              path("m.json"),
          kSource);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = eval_table(r.out);
  ASSERT_TRUE(rows.count("cube_reprojection_error_px.median")) << r.out;
  const Row& cube = rows.at("cube_reprojection_error_px.median");
  EXPECT_EQ(cube.value, "nan");
  EXPECT_EQ(cube.target, "<= 3");
  EXPECT_EQ(cube.status, "MISSED") << r.out;
  EXPECT_NE(r.out.find("MISSED  (0 frames with a pose)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_text(path("m.json")));
  EXPECT_TRUE(j["metrics"]["cube_reprojection_error_px.median"].is_null());
  EXPECT_EQ(j["metrics"]["detection_rate.palm_pose"].get<double>(), 0.0);
  EXPECT_EQ(rows.at("false_hand_rate.no_hand").status, "ok");
}

// --version names what a bug report needs: the commit of this checkout, the plugin ABI, the
// libraries.
TEST_F(CliCommands, VersionNamesTheCommitTheAbiAndTheLibraries) {
  const Result r = run("--version", kSource);
  ASSERT_EQ(r.code, 0) << r.out;
  const bool checkout = fs::exists(fs::path(HANDFLOW_SOURCE_DIR) / ".git");
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(checkout ? "\ncommit: [0-9a-f]{7,}(-dirty)?\n" : "\ncommit: unknown")))
      << r.out;
  EXPECT_NE(r.out.find("plugin ABI: " + std::to_string(kPluginAbiVersion) + "\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(std::string("OpenCV: ") + CV_VERSION), std::string::npos) << r.out;
  for (const char* lib : {"oneTBB: ", "spdlog: ", "XNNPACK", "compiler: "})
    EXPECT_NE(r.out.find(lib), std::string::npos) << lib << "\n" << r.out;
}

TEST_F(CliCommands, EvalErrorsExitOneOrTwo) {
  // A graph without an evaluator: exit 2, naming the graphs that have one.
  Result r = run("eval graphs/synthetic_preview.yaml", kSource);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("graphs/synthetic_preview.yaml: no evaluation 'synthetic_preview' for graph "
                       "'synthetic_preview' (set 'evaluation: NAME' in the graph file); "
                       "evaluations:"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" lack2014_hand_pose"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("never.json")));
  // A variant naming an evaluation that does not exist: exit 2, naming it and the file.
  const std::string g =
      write("variant.yaml",
            "graph: my_variant\nevaluation: lack2014_hand_pse\nnodes:\n"
            "  - id: camera\n    type: test_source\n"
            "  - id: sink\n    type: null_sink\n    inputs: { in: camera.image }\n");
  r = run("eval " + g + " --json " + path("never.json"), kSource);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("variant.yaml: no evaluation 'lack2014_hand_pse' for graph 'my_variant'"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(path("never.json")));
  // `evaluation:` must be a plain string.
  const std::string bad =
      write("bad_eval.yaml",
            "graph: my_variant\nevaluation: [a, b]\nnodes:\n"
            "  - id: camera\n    type: test_source\n"
            "  - id: sink\n    type: null_sink\n    inputs: { in: camera.image }\n");
  r = run("validate " + bad, kSource);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad_eval.yaml:2:"), std::string::npos) << r.out;
  // A node that cannot open in the evaluated graph: a runtime error, exit 1, naming it.
  r = run(
      "eval graphs/ng2014_stereo_ar.yaml --quick --set rect_left.calibration=/nonexistent/r.yml "
      "--json " +
          path("never.json"),
      kSource);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("node 'rect_left' (stereo_rectify) cannot open"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(path("never.json")));
  // Parameters that contradict each other are a graph error: exit 2, the --set named.
  r = run("eval graphs/ng2014_stereo_ar.yaml --quick --set skin_left.cr_min=200", kSource);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--set skin_left.cr_min=200: parameter 'cr_min' of node 'skin_left' "
                       "(skin_mask) must not exceed 'cr_max' (173)"),
            std::string::npos)
      << r.out;
  // Bad arguments and unknown parameters: exit 2 before anything runs.
  EXPECT_EQ(run("eval graphs/ng2014_stereo_ar.yaml --bogus", kSource).code, 2);
  EXPECT_EQ(run("eval graphs/ng2014_stereo_ar.yaml --set skin_left.no_such=1", kSource).code, 2);
  EXPECT_EQ(run("eval", kSource).code, 2);
}

TEST_F(CliCommands, RenderDatasetWritesFramesAndTruth) {
  const Result r = run("render-dataset rgbd palm_pose " + path("rgbd") + " --frames 3 --seed 4");
  ASSERT_EQ(r.code, 0) << r.out;
  for (int i = 0; i < 3; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d.png", i);
    const cv::Mat color = cv::imread(path("rgbd") + "/color/" + name, cv::IMREAD_UNCHANGED);
    const cv::Mat depth = cv::imread(path("rgbd") + "/depth/" + name, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(color.empty()) << name;
    ASSERT_FALSE(depth.empty()) << name;
    EXPECT_EQ(color.type(), CV_8UC3);
    EXPECT_EQ(depth.type(), CV_16UC1);
    EXPECT_EQ(color.size(), depth.size());
  }
  EXPECT_FALSE(fs::exists(path("rgbd") + "/color/000003.png"));
  // One truth line per frame; the depth PNG is in millimetres where the truth puts the palm.
  std::ifstream truth(path("rgbd") + "/truth.jsonl");
  int frame = 0;
  for (std::string line; std::getline(truth, line); ++frame) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["frame"], frame);
    const auto& t = j;  // the GroundTruth itself (jsonl_writer wraps it, render-dataset does not)
    ASSERT_TRUE(t["hand_present"].get<bool>()) << frame;
    EXPECT_EQ(t["fingers"].size(), 5u);
    char name[16];
    std::snprintf(name, sizeof name, "%06d.png", frame);
    const cv::Mat depth = cv::imread(path("rgbd") + "/depth/" + name, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(depth.empty());
    const cv::Point c(cvRound(t["palm_center2d"][0].get<double>()),
                      cvRound(t["palm_center2d"][1].get<double>()));
    const double z = t["palm_center3d"][2].get<double>();
    EXPECT_NEAR(depth.at<uint16_t>(c), z, 30) << name << " at " << c;
  }
  EXPECT_EQ(frame, 3);
  // The same seed gives the same frames; another seed another scene.
  ASSERT_EQ(run("render-dataset rgbd palm_pose " + path("again") + " --frames 1 --seed 4").code, 0);
  ASSERT_EQ(run("render-dataset rgbd palm_pose " + path("other") + " --frames 1 --seed 5").code, 0);
  const cv::Mat a = cv::imread(path("rgbd") + "/color/000000.png"),
                b = cv::imread(path("again") + "/color/000000.png"),
                c = cv::imread(path("other") + "/color/000000.png");
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);
  // Stereo pairs, and the errors.
  ASSERT_EQ(run("render-dataset stereo palm_pose " + path("stereo") + " --frames 2").code, 0);
  EXPECT_FALSE(cv::imread(path("stereo") + "/left/000001.png").empty());
  EXPECT_FALSE(cv::imread(path("stereo") + "/right/000001.png").empty());
  Result bad = run("render-dataset sonar palm_pose " + path("x"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("sonar"), std::string::npos) << bad.out;
  EXPECT_EQ(run("render-dataset rgbd palm_pose").code, 2);
  EXPECT_EQ(run("render-dataset rgbd no_such_sequence " + path("y")).code, 2);
}

TEST_F(CliCommands, SynthRealismReportsRealAndSyntheticRows) {
  // Without real images the real row says so; the synthetic rows are measured either way.
  fs::create_directories(path("empty"));
  Result r = run("synth-realism --frames 2 --data " + path("empty"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("real: hands/skin-masks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(no images found)"), std::string::npos) << r.out;
  for (const char* row : {"synthetic_rgbd", "synthetic_stereo (left)", "synthetic_egocentric"}) {
    const auto at = r.out.find(row);
    ASSERT_NE(at, std::string::npos) << row << "\n" << r.out;
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    EXPECT_EQ(line.find("(no images found)"), std::string::npos) << line;
    EXPECT_NE(line.find('%'), std::string::npos) << line;
  }
  EXPECT_EQ(run("synth-realism --bogus 1").code, 2);
  // With the real data: the README's 30 skin-mask images.
  HF_REQUIRE_DATA(masks, "hands/skin-masks");
  r = run("synth-realism --frames 2 --data '" + fs::absolute(hf::data_dir()).string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto at = r.out.find("real: hands/skin-masks");
  ASSERT_NE(at, std::string::npos) << r.out;
  const int images = std::atoi(r.out.c_str() + r.out.find_first_not_of(' ', at + 22));
  HF_REQUIRE_COUNT(images, 30, "skin-mask images in the report");
}

const char* kGraph = R"(graph: cmd_demo
nodes:
  - id: src
    type: test_source
    params: { frames: 40, width: 64, height: 48 }
  - id: work
    type: identity
    inputs: { in: src.image }
    params: { work_us: 200 }
  - id: video
    type: video_writer
    inputs: { image: work.out }
    params: { path: demo.avi }
)";

TEST_F(CliCommands, ValidateSucceedsWithCountsAndChecksOverrides) {
  const std::string g = write("g.yaml", kGraph);
  Result r = run("validate " + g);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(g + ": graph 'cmd_demo' is valid: 3 nodes (1 sources)"), std::string::npos)
      << r.out;
  r = run("validate " + g + " --set src.width=32 --swap work=serial_identity");
  EXPECT_EQ(r.code, 0) << r.out;
  // Overrides are validated like the file: an out-of-range value, an unknown type.
  EXPECT_EQ(run("validate " + g + " --set src.width=0").code, 2);
  r = run("validate " + g + " --swap work=no_such_type");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no_such_type"), std::string::npos) << r.out;
}

// --profile writes a Chrome trace with one slice per node call, named after the node, carrying
// its frame; --threads 1 puts every slice on one thread.
TEST_F(CliCommands, ProfileTraceHasOneSlicePerNodeAndFrameAndThreadsBoundTheWorkers) {
  const std::string g = write("g.yaml", kGraph);
  auto trace_of = [&](int threads) {
    const std::string t = path("trace" + std::to_string(threads) + ".json");
    const Result r = run("run " + g + " --frames 12 --threads " + std::to_string(threads) +
                         " --profile " + t + " --out " + path("o" + std::to_string(threads)));
    EXPECT_EQ(r.code, 0) << r.out;
    return nlohmann::json::parse(read_text(t));
  };
  for (int threads : {1, 2}) {
    const auto j = trace_of(threads);
    ASSERT_TRUE(j.contains("traceEvents"));
    std::map<std::string, std::multiset<int>> frames;
    std::set<int> tids;
    for (const auto& e : j["traceEvents"]) {
      if (e["ph"] != "X") continue;
      frames[e["name"].get<std::string>()].insert(e["args"]["frame"].get<int>());
      tids.insert(e["tid"].get<int>());
      EXPECT_GE(e["dur"].get<double>(), 0);
    }
    for (const char* node : {"src", "work", "video"}) {
      std::multiset<int> want;
      for (int f = 0; f < 12; ++f) want.insert(f);
      EXPECT_EQ(frames[node], want) << node << " with " << threads << " threads";
    }
    // The identity's 200 us of busy work is timed on every call.
    EXPECT_EQ(frames.size(), 3u);
    EXPECT_GE(tids.size(), 1u);
    EXPECT_LE(tids.size(), static_cast<size_t>(threads)) << "threads " << threads;
  }
  EXPECT_EQ(run("run " + g + " --threads -1").code, 2);
  EXPECT_EQ(run("run " + g + " --profile").code, 2);
}

// The trace names the process after the graph and each slice's node type, links each frame's
// slices by a flow (start, steps, finish, each inside a slice of its thread) and counts the frames
// in flight.
TEST_F(CliCommands, ProfileTraceHasNamesFlowsAndAFramesInFlightCounter) {
  const std::string g = write("g.yaml", kGraph);
  const std::string t = path("trace.json");
  const Result r =
      run("run " + g + " --frames 12 --threads 2 --profile " + t + " --out " + path("o"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(read_text(t));
  bool process_named = false;
  std::map<int, std::vector<std::pair<double, double>>> slices;  // tid -> [ts, ts + dur]
  std::map<int, std::string> flow;                               // frame -> phases in order
  std::vector<int> counter;
  for (const auto& e : j["traceEvents"]) {
    const std::string ph = e["ph"];
    if (ph == "M" && e["name"] == "process_name")
      process_named = e["args"]["name"] == "handflow: cmd_demo";
    if (ph == "X") {
      EXPECT_EQ(e["args"]["type"], e["cat"]);
      const std::map<std::string, std::string> types = {
          {"src", "test_source"}, {"work", "identity"}, {"video", "video_writer"}};
      EXPECT_EQ(e["args"]["type"], types.at(e["name"]));
      slices[e["tid"]].emplace_back(e["ts"].get<double>(),
                                    e["ts"].get<double>() + e["dur"].get<double>());
    }
    if (ph == "C") counter.push_back(e["args"]["frames"]);
  }
  EXPECT_TRUE(process_named);
  for (const auto& e : j["traceEvents"]) {
    const std::string ph = e["ph"];
    if (ph != "s" && ph != "t" && ph != "f") continue;
    flow[e["id"].get<int>()] += ph;
    bool inside = false;
    for (const auto& [a, b] : slices[e["tid"]])
      inside |= e["ts"].get<double>() >= a && e["ts"].get<double>() <= b;
    EXPECT_TRUE(inside) << e.dump();
  }
  ASSERT_EQ(flow.size(), 12u);
  for (const auto& [frame, phases] : flow) EXPECT_EQ(phases, "stf") << "frame " << frame;
  ASSERT_FALSE(counter.empty());
  EXPECT_EQ(counter.back(), 0);
  EXPECT_GE(*std::max_element(counter.begin(), counter.end()), 1);
}

TEST_F(CliCommands, NodesOutWritesTheCatalogueItPrints) {
  const Result printed = run("nodes --markdown");
  ASSERT_EQ(printed.code, 0);
  const Result r = run("nodes --markdown --out " + path("CATALOGUE.md"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_text(path("CATALOGUE.md")), printed.out);
  EXPECT_EQ(r.out.find("### identity"), std::string::npos) << "--out writes the file, not stdout";
  ASSERT_EQ(run("nodes --json --out " + path("nodes.json")).code, 0);
  const auto j = nlohmann::json::parse(read_text(path("nodes.json")));
  EXPECT_GT(j.size(), 50u);
  EXPECT_NE(run("nodes --markdown --out /nonexistent/dir/x.md").code, 0);
}

// A swap changes what the graph computes: the colour pass-through swapped for to_grey writes
// grey frames (B = G = R) where the file's graph writes colour ones, and the swapped-in type's
// note names the parameter it drops.
TEST_F(CliCommands, SwapChangesTheOutput) {
  const std::string g = write("swap.yaml", R"(graph: swap_demo
nodes:
  - id: src
    type: test_source
    params: { frames: 3, width: 64, height: 48 }
  - id: work
    type: gamma_lut
    inputs: { image: src.image }
    params: { gamma: 1.0 }
  - id: png
    type: image_writer
    inputs: { image: work.image }
    params: { path: "f/%03d.png" }
)");
  auto spread = [](const cv::Mat& img) {  // the largest channel difference in the image
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    if (ch.size() == 1) return 0.0;
    return std::max(cv::norm(ch[0], ch[1], cv::NORM_INF), cv::norm(ch[1], ch[2], cv::NORM_INF));
  };
  Result r = run("run " + g + " --out " + path("as_is"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("run " + g + " --swap work=to_grey --out " + path("swapped"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("gamma"), std::string::npos) << "the dropped parameter is named\n" << r.out;
  for (const char* f : {"000.png", "001.png", "002.png"}) {
    const cv::Mat colour = cv::imread(path("as_is") + "/f/" + f, cv::IMREAD_UNCHANGED);
    const cv::Mat grey = cv::imread(path("swapped") + "/f/" + f, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(colour.empty()) << f;
    ASSERT_FALSE(grey.empty()) << f;
    EXPECT_GT(spread(colour), 10) << f << ": the source is coloured";
    EXPECT_EQ(spread(grey), 0) << f;
    cv::Mat expect, got = grey;
    cv::cvtColor(colour, expect, cv::COLOR_BGR2GRAY);
    if (got.channels() == 3) cv::cvtColor(grey, got, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::norm(got, expect, cv::NORM_INF), 0) << f;
  }
}

// The joint-angle nodes' finger model lists must have one entry per phalanx (or finger): a list
// of the wrong length is a validation error (the spec's check: exit 2, its --set named), naming
// the node, the list and the count, before anything runs.
TEST_F(CliCommands, FingerModelListOfTheWrongLengthNamesTheNodeAndTheList) {
  Result r =
      run("run graphs/lack2014_hand_pose.headless.yaml --frames 2 --set "
          "'angles.phalanx_mm=[30, 20]' --out " +
              path("o"),
          kSource);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--set angles.phalanx_mm=[30, 20]: parameter 'phalanx_mm' of node 'angles' "
                       "(lack_depth_angles) expected 15 values (three per finger: thumb, index, "
                       "middle, ring, little), got 2"),
            std::string::npos)
      << r.out;
  r =
      run("run graphs/lack2014_hand_pose.headless.yaml --frames 2 --set "
          "'angles.rest_splay_deg=[0, 5, 0, -5]' --out " +
              path("o"),
          kSource);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("parameter 'rest_splay_deg' of node 'angles' (lack_depth_angles) expected 5 "
                       "values (one per finger"),
            std::string::npos)
      << r.out;
  // lack_joint_angles in the same synthetic chain (fingers only: its one input).
  std::string text = read_text(fs::path(kSource) / "graphs/lack2014_hand_pose.headless.yaml");
  const auto at = text.find("    type: lack_depth_angles");
  ASSERT_NE(at, std::string::npos);
  text =
      text.substr(0, at) + "    type: lack_joint_angles\n    inputs: { fingers: kalman.fingers }\n";
  const std::string joint = write("joint_angles.yaml", text);
  ASSERT_EQ(run("validate " + joint, kSource).code, 0);
  r = run("run " + joint + " --frames 1 --set 'angles.phalanx_mm=[30]' --out " + path("o"),
          kSource);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("parameter 'phalanx_mm' of node 'angles' (lack_joint_angles) expected 15"),
            std::string::npos)
      << r.out;
  // A value out of range is a validation error (exit 2) like any other parameter's.
  EXPECT_EQ(run("validate graphs/lack2014_hand_pose.yaml --set "
                "'angles.phalanx_radius_mm=[1, -2, 3]'",
                kSource)
                .code,
            2);
  // The defaults are the synthetic hand's: setting them explicitly changes nothing.
  r =
      run("run graphs/lack2014_hand_pose.yaml --frames 30 --set camera.sequence=lateral_bend "
          "--out " +
              path("default"),
          kSource);
  ASSERT_EQ(r.code, 0) << r.out;
  r =
      run("run graphs/lack2014_hand_pose.yaml --frames 30 --set camera.sequence=lateral_bend "
          "--set 'angles.phalanx_mm=[32, 28, 0, 34, 21, 17, 37, 23, 17, 35, 22, 17, 28, 17, 15]' "
          "--out " +
              path("explicit"),
          kSource);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_text(path("default") + "/pose.jsonl"),
            read_text(path("explicit") + "/pose.jsonl"));
  EXPECT_FALSE(read_text(path("default") + "/pose.jsonl").empty());
}

}  // namespace
}  // namespace hf::e2e
