// graphs/egocentric_swipe.live.yaml on a live MJPEG stream served the way the ESP32 camera's
// CameraWebServer serves it (tests/common/mjpeg_server.hpp), from EgoGestAR's swipe videos,
// through the `handflow` binary: the swipe comes out while the stream runs, and when the graph
// is slower than the stream frames are dropped at the source, not queued.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/common/mjpeg_server.hpp"
#include "tests/common/test_data.hpp"
#include "tests/e2e/cli_support.hpp"

namespace {

using hf::e2e::kBin;
using hf::e2e::Result;
using hf::e2e::sh;
const std::string kGraph = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/egocentric_swipe.live.yaml";

std::vector<nlohmann::json> jsonl(const std::filesystem::path& p) {
  std::vector<nlohmann::json> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

// Runs the live graph on `server` with `handflow bench` (the report gives the source's admitted
// and dropped frames); outputs and report.json in `dir`.
nlohmann::json run_live(const hf::test::MjpegServer& server, const std::filesystem::path& dir,
                        const std::string& extra = "") {
  const Result r = sh(kBin + " bench " + kGraph + " --set camera.uri=" + server.url() + " --out " +
                      dir.string() + " --json " + (dir / "report.json").string() + " " + extra);
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "report.json");
  EXPECT_TRUE(in.good()) << r.out;
  nlohmann::json j;
  if (in.good()) in >> j;
  return j;
}

TEST(LiveStream, SwipeFromTheCameraStream) {
  HF_REQUIRE_DATA(video, "hands/egogestar/testvideo_left_1.mp4");
  hf::test::MjpegServer server(hf::test::MjpegServer::jpegs_of(video.string()), 30);
  const auto dir = hf::e2e::fresh_test_dir("handflow-live");
  const nlohmann::json report = run_live(server, dir);
  server.wait();
  ASSERT_GT(server.sent(), 80);  // the clip is 93 frames
  const auto events = jsonl(dir / "swipes.jsonl");
  ASSERT_EQ(events.size(), 1u) << "one swipe in testvideo_left_1";
  EXPECT_EQ(events[0]["value"]["direction"], "left");
  // Every frame the server sent was captured: admitted or dropped (a loaded machine may drop).
  ASSERT_TRUE(report.contains("sources")) << report.dump();
  const auto& cam = report["sources"][0];
  EXPECT_EQ(cam["id"], "camera");
  EXPECT_EQ(cam["overflow"], "drop_oldest");
  EXPECT_EQ(cam["frames"].get<int>() + cam["dropped"].get<int>(), server.sent());
  // The frames' times are capture times on the stream (it has no clock of its own): the swipe
  // is recognised within the clip's 3.1 s, not at a time of -3.7e17 s.
  const double t = events[0]["value"]["time_s"];
  EXPECT_GT(t, 0.5);
  EXPECT_LT(t, 20.0);
}

TEST(LiveStream, DropsFramesWhenTheGraphIsSlowerThanTheStream) {
  HF_REQUIRE_DATA(video, "hands/egogestar/testvideo_right_1.mp4");
  // As fast as the socket takes them (hundreds of frames a second): one thread of the graph
  // cannot keep up, so the source must drop, and the ring between capture and graph never holds
  // more than queue_capacity frames.
  hf::test::MjpegServer server(hf::test::MjpegServer::jpegs_of(video.string()), 0);
  const auto dir = hf::e2e::fresh_test_dir("handflow-live");
  const nlohmann::json report = run_live(server, dir, "--threads 1");
  server.wait();
  ASSERT_TRUE(report.contains("sources")) << report.dump();
  const auto& cam = report["sources"][0];
  const int admitted = cam["frames"], dropped = cam["dropped"];
  EXPECT_EQ(admitted + dropped, server.sent());
  EXPECT_GT(dropped, 0) << "a graph slower than its stream must drop frames";
  // Not queued: frames in flight stay within the credits (max_in_flight 4).
  EXPECT_LE(report["max_frames_in_flight"].get<int>(), 4);
}

TEST(LiveStream, UnreachableCameraIsAClearError) {
  // A port nothing listens on: the error names the node and the URL, exit 1, nothing written.
  const auto dir = hf::e2e::fresh_test_dir("handflow-live");
  const Result r = sh(kBin + " run " + kGraph + " --set camera.uri=http://127.0.0.1:9/stream" +
                      " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("camera"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("http://127.0.0.1:9/stream"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "swipes.jsonl"));
}

}  // namespace
