// plugins/dds through two processes of the real handflow binary on the loopback interface
// (CYCLONEDDS_URI = plugins/dds/cyclonedds_loopback.xml), each test on a DDS domain of its own
// (from its process id, so parallel ctest runs do not meet): the split Ng graph against the
// one-process graph, a subscriber started before or after the publisher, a subscriber that
// restarts, the end of stream, best effort against reliable with a slow subscriber, mismatched
// types on one topic, bad parameters, and `handflow split`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
const std::string kBin = std::string(HANDFLOW_BINARY_DIR) + "/handflow";
const std::string kSrc = HANDFLOW_SOURCE_DIR;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<nlohmann::json> read_jsonl(const fs::path& p) {
  std::vector<nlohmann::json> v;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) v.push_back(nlohmann::json::parse(line));
  return v;
}

class DdsE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = 1 + static_cast<int>(getpid() % 229);
    dir_ = fs::temp_directory_path() /
           ("handflow-dds-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    env_ = "CYCLONEDDS_URI='file://" + kSrc + "/plugins/dds/cyclonedds_loopback.xml' " +
           "HANDFLOW_BUILD_DIR='" + std::string(HANDFLOW_BINARY_DIR) +
           "' ROS_DOMAIN_ID=" + std::to_string(domain_) + " ";
  }
  void TearDown() override {
    for (pid_t p : running_) kill(p, SIGKILL), waitpid(p, nullptr, 0);
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Writes a graph file into the test folder.
  fs::path graph(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << "graph: " << name << "\nplugins: [\"" << HANDFLOW_PLUGIN_DIR
                     << "/dds.so\"]\n"
                     << text;
    return p;
  }
  // Starts `handflow ARGS` in the background, its stdout and stderr into <log>.log.
  pid_t start(const std::string& args, const std::string& log, const std::string& env = "") {
    const std::string cmd = "cd '" + kSrc + "' && " + env_ + env + kBin + " " + args + " > '" +
                            (dir_ / (log + ".log")).string() + "' 2>&1";
    const pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    running_.push_back(pid);
    return pid;
  }
  // Waits for a process started by start(); its exit code, or -1 if it did not end in time
  // (then it is killed: a hang).
  int wait(pid_t pid, double limit_s = 120) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(-pid, SIGKILL);
        waitpid(pid, &status, 0);
        forget(pid);
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    forget(pid);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  int run(const std::string& args, const std::string& log, const std::string& env = "") {
    return wait(start(args, log, env));
  }
  std::string log(const std::string& name) { return read_text(dir_ / (name + ".log")); }
  std::string topic() const { return "test/t" + std::to_string(domain_); }
  // A publisher of `frames` 64x48 images on topic().
  fs::path publisher(const std::string& extra_source, const std::string& extra_pub, int frames) {
    return graph("pub", "nodes:\n  - id: src\n    type: test_source\n    params: { frames: " +
                            std::to_string(frames) + ", width: 64, height: 48, pattern: noise" +
                            extra_source + " }\n  - id: pub\n    type: dds_publish\n" +
                            "    inputs: { in: src.image }\n    params: { topic: " + topic() +
                            extra_pub + " }\n");
  }
  // A subscriber of topic() writing every frame it receives to frames.jsonl.
  fs::path subscriber(const std::string& name, const std::string& extra_sub,
                      const std::string& sink = "") {
    return graph(name, "nodes:\n  - id: sub\n    type: dds_subscribe\n    params: { topic: " +
                           topic() + extra_sub + " }\n" + sink +
                           "  - id: log\n    type: jsonl_writer\n    inputs: { in: " +
                           (sink.empty() ? "sub.out" : "slow.out") +
                           " }\n    params: { path: frames.jsonl, skip_empty: true }\n");
  }
  // "frames A..B, M missing" of a subscriber's summary line.
  struct Summary {
    long long samples = -1, first = -2, last = -2, missing = -1;
  };
  static Summary summary(const std::string& log) {
    static const std::regex re(
        R"(dds_subscribe 'sub': (\d+) samples on \S+, frames (-?\d+)\.\.(-?\d+), (\d+) missing)");
    std::smatch m;
    Summary s;
    if (std::regex_search(log, m, re))
      s = {std::stoll(m[1]), std::stoll(m[2]), std::stoll(m[3]), std::stoll(m[4])};
    return s;
  }
  static long long waited(const std::string& log) {
    static const std::regex re(R"(dds_publish 'pub': (\d+) samples on \S+ \(waited on (\d+))");
    std::smatch m;
    return std::regex_search(log, m, re) ? std::stoll(m[2]) : -1;
  }
  void forget(pid_t pid) { std::erase(running_, pid); }
  // Waits (up to 60 s) until `p` exists and is not empty.
  static bool wait_for_file(const fs::path& p) {
    for (int i = 0; i < 3000; ++i) {
      std::error_code ec;
      if (fs::exists(p, ec) && fs::file_size(p, ec) > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  static long long sent(const std::string& log) {
    static const std::regex re(R"(dds_publish 'pub': (\d+) samples)");
    std::smatch m;
    return std::regex_search(log, m, re) ? std::stoll(m[1]) : -1;
  }

  int domain_ = 0;
  fs::path dir_;
  std::string env_;
  std::vector<pid_t> running_;
};

// The target: the split graph's poses are the one-process graph's, frame by frame, none lost.
TEST_F(DdsE2E, SplitStereoGraphGivesTheOneProcessPosesFrameByFrame) {
  const int frames = 240;
  ASSERT_EQ(run("run graphs/ng2014_stereo_ar.yaml --frames " + std::to_string(frames) + " --out '" +
                    (dir_ / "one").string() + "'",
                "one"),
            0)
      << log("one");
  const pid_t cam =
      start("run graphs/ng2014_stereo_ar.dds_camera.yaml --frames " + std::to_string(frames) +
                " --out '" + (dir_ / "ng2014_stereo_ar_dds_camera").string() + "'",
            "camera");
  // The rest reads the rig the camera writes at open.
  ASSERT_TRUE(wait_for_file(dir_ / "ng2014_stereo_ar_dds_camera" / "stereo_rig.yml"))
      << log("camera");
  const int rest = run("run graphs/ng2014_stereo_ar.dds_rest.yaml --out '" +
                           (dir_ / "ng2014_stereo_ar_dds_rest").string() + "'",
                       "rest");
  ASSERT_EQ(wait(cam), 0) << log("camera");
  ASSERT_EQ(rest, 0) << log("rest");
  const auto one = read_jsonl(dir_ / "one" / "pose.jsonl");
  const auto split = read_jsonl(dir_ / "ng2014_stereo_ar_dds_rest" / "pose.jsonl");
  ASSERT_EQ(one.size(), static_cast<size_t>(frames));
  ASSERT_EQ(split.size(), one.size());
  for (size_t i = 0; i < one.size(); ++i) ASSERT_EQ(split[i], one[i]) << "frame " << i;
  EXPECT_EQ(read_text(dir_ / "one" / "pose.jsonl"),
            read_text(dir_ / "ng2014_stereo_ar_dds_rest" / "pose.jsonl"));
  EXPECT_NE(log("rest").find("camera_left': " + std::to_string(frames) +
                             " samples on rt/ng2014_stereo_ar/camera/left, frames 0.." +
                             std::to_string(frames - 1) + ", 0 missing"),
            std::string::npos)
      << log("rest");
  EXPECT_NE(log("rest").find("camera_right': " + std::to_string(frames) + " samples"),
            std::string::npos)
      << log("rest");
}

// Subscriber first: it waits for the publisher, gets every frame, and ends with its stream.
TEST_F(DdsE2E, SubscriberStartedBeforePublisherGetsEveryFrameAndTheEndOfStream) {
  const pid_t sub = start(
      "run '" + subscriber("sub", "").string() + "' --out '" + (dir_ / "sub_out").string() + "'",
      "sub");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(run("run '" + publisher("", ", wait_for_subscribers: 1", 150).string() + "'", "pub"), 0)
      << log("pub");
  // The end of stream reaches the subscriber: it exits on its own (no timeout_s set).
  ASSERT_EQ(wait(sub, 60), 0) << log("sub");
  EXPECT_NE(log("sub").find("the publisher ended the stream"), std::string::npos) << log("sub");
  const Summary s = summary(log("sub"));
  EXPECT_EQ(s.samples, 150) << log("sub");
  EXPECT_EQ(s.first, 0);
  EXPECT_EQ(s.last, 149);
  EXPECT_EQ(s.missing, 0);
  const auto lines = read_jsonl(dir_ / "sub_out" / "frames.jsonl");
  ASSERT_EQ(lines.size(), 150u);
  for (size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["frame"], static_cast<int>(i));
    EXPECT_DOUBLE_EQ(lines[i]["t"].get<double>(), i / 30.0);  // the publisher's media time
    EXPECT_EQ(lines[i]["type"], "Mat");
  }
}

// Subscriber late: the frames before it joined are missing (counted), the rest arrive under their
// own indices, to the end of the stream.
TEST_F(DdsE2E, SubscriberStartedAfterPublisherGetsTheRestUnderTheirIndices) {
  const pid_t pub =
      start("run '" + publisher(", live: true, fps: 60", "", 300).string() + "'", "pub");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(run("run '" + subscriber("sub", "").string() + "' --out '" +
                    (dir_ / "sub_out").string() + "'",
                "sub"),
            0)
      << log("sub");
  ASSERT_EQ(wait(pub), 0) << log("pub");
  // The live source may drop a frame at capture (its own drop_oldest ring): what it published
  // is what counts.
  const long long n = sent(log("pub"));
  ASSERT_GT(n, 250) << log("pub");
  const Summary s = summary(log("sub"));
  EXPECT_GT(s.first, 0) << log("sub");
  EXPECT_EQ(s.last, n - 1) << log("sub");
  EXPECT_EQ(s.missing, s.first) << log("sub");
  EXPECT_EQ(s.samples, n - s.first) << log("sub");
  const auto lines = read_jsonl(dir_ / "sub_out" / "frames.jsonl");
  ASSERT_EQ(static_cast<long long>(lines.size()), s.samples);
  for (size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i]["frame"], s.first + i);
}

// A subscriber stops (SIGTERM) and another takes its place: the publisher goes on to its last
// frame without hanging; the second subscriber counts the frames it missed.
TEST_F(DdsE2E, SubscriberRestartLeavesThePublisherRunning) {
  const std::string sub1 =
      "run '" + subscriber("sub", "").string() + "' --out '" + (dir_ / "sub1_out").string() + "'";
  const pid_t first = start(sub1, "sub1");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const pid_t pub =
      start("run '" + publisher(", live: true, fps: 60", "", 720).string() + "'", "pub");
  // The first subscriber receives (its output file grows), then stops.
  ASSERT_TRUE(wait_for_file(dir_ / "sub1_out" / "frames.partial.jsonl")) << log("sub1");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(-first, SIGTERM);
  EXPECT_EQ(wait(first, 30), 143) << log("sub1");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(run("run '" + subscriber("sub", "").string() + "' --out '" +
                    (dir_ / "sub2_out").string() + "'",
                "sub2"),
            0)
      << log("sub2");
  ASSERT_EQ(wait(pub, 60), 0) << log("pub");
  const long long n = sent(log("pub"));
  EXPECT_GT(n, 650) << log("pub");  // the live source's own capture drops aside, all of them
  const Summary a = summary(log("sub1")), b = summary(log("sub2"));
  EXPECT_GT(a.samples, 0) << log("sub1");
  EXPECT_GT(b.first, a.last) << log("sub2");
  EXPECT_EQ(b.last, n - 1) << log("sub2");
  EXPECT_EQ(b.missing, b.first) << log("sub2");
  EXPECT_EQ(b.samples, n - b.first) << log("sub2");
}

// A slow subscriber: best effort drops and counts what it could not take; reliable makes the
// publisher wait (it reports the writes it waited on) and loses nothing.
TEST_F(DdsE2E, SlowSubscriberBestEffortDropsReliableBackpressures) {
  const std::string slow =
      "  - id: slow\n    type: identity\n    inputs: { in: sub.out }\n    params: { work_us: "
      "20000 }\n";
  for (const std::string qos : {"best_effort", "reliable"}) {
    SCOPED_TRACE(qos);
    const std::string q = ", reliability: " + qos + ", depth: 2";
    const pid_t sub = start("run '" + subscriber("sub", q, slow).string() + "' --out '" +
                                (dir_ / ("out_" + qos)).string() + "'",
                            "sub_" + qos);
    ASSERT_EQ(run("run '" + publisher("", q + ", wait_for_subscribers: 1", 200).string() + "'",
                  "pub_" + qos),
              0)
        << log("pub_" + qos);
    ASSERT_EQ(wait(sub, 90), 0) << log("sub_" + qos);
    const Summary s = summary(log("sub_" + qos));
    const auto lines = read_jsonl(dir_ / ("out_" + qos) / "frames.jsonl");
    EXPECT_EQ(static_cast<long long>(lines.size()), s.samples);
    if (qos == "best_effort") {
      EXPECT_GT(s.missing, 0) << log("sub_" + qos);
      EXPECT_LT(s.samples, 200) << log("sub_" + qos);
      EXPECT_EQ(s.samples + s.missing, s.last + 1) << log("sub_" + qos);
    } else {
      EXPECT_EQ(s.samples, 200) << log("sub_" + qos);
      EXPECT_EQ(s.missing, 0) << log("sub_" + qos);
      EXPECT_GT(waited(log("pub_" + qos)), 0) << log("pub_" + qos);
    }
  }
}

// CompressedImage: PNG arrives pixel for pixel, JPEG close to it; `json` carries a packet's JSON
// form as the sender wrote it. Each frame's image is written on both sides and compared.
TEST_F(DdsE2E, CompressedImagesAndJsonArriveAsSent) {
  struct Case {
    std::string message, pattern;
    double max_mean_error;  // per channel, 0-255
  };
  for (const Case& c : {Case{"compressed, format: png", "noise", 0.0},
                        Case{"compressed, format: jpeg, quality: 95", "gradient", 3.0},
                        Case{"json", "checker", -1}}) {
    SCOPED_TRACE(c.message);
    const fs::path pub =
        graph("pub",
              "nodes:\n  - id: src\n    type: test_source\n    params: { frames: 20, width: 160, "
              "height: 120, pattern: " +
                  c.pattern +
                  " }\n  - id: pub\n    type: dds_publish\n"
                  "    inputs: { in: src.image }\n    params: { topic: " +
                  topic() + ", wait_for_subscribers: 1, message: " + c.message +
                  " }\n"
                  "  - id: img\n    type: image_writer\n    inputs: { image: src.image }\n"
                  "    params: { path: \"%03d.png\" }\n  - id: log\n    type: jsonl_writer\n"
                  "    inputs: { in: src.image }\n    params: { path: sent.jsonl }\n");
    const std::string kind = c.message.substr(0, c.message.find(','));
    const std::string sink =
        kind == "json" ? ""
                       : "  - id: img\n    type: image_writer\n    inputs: { image: sub.out }\n"
                         "    params: { path: \"%03d.png\" }\n";
    const fs::path sub = graph("sub",
                               "nodes:\n  - id: sub\n    type: dds_subscribe\n    params: "
                               "{ topic: " +
                                   topic() + ", message: " + kind + " }\n" + sink +
                                   "  - id: log\n    type: jsonl_writer\n"
                                   "    inputs: { in: sub.out }\n    params: { path: "
                                   "got.jsonl }\n");
    fs::remove_all(dir_ / "a");
    fs::remove_all(dir_ / "b");
    const pid_t s =
        start("run '" + sub.string() + "' --out '" + (dir_ / "b").string() + "'", "sub");
    ASSERT_EQ(run("run '" + pub.string() + "' --out '" + (dir_ / "a").string() + "'", "pub"), 0)
        << log("pub");
    ASSERT_EQ(wait(s, 60), 0) << log("sub");
    const auto sent = read_jsonl(dir_ / "a" / "sent.jsonl"),
               got = read_jsonl(dir_ / "b" / "got.jsonl");
    ASSERT_EQ(got.size(), 20u) << log("sub");
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i]["frame"], sent[i]["frame"]);
      EXPECT_EQ(got[i]["value"], sent[i]["value"]);  // a Mat's JSON form: its size and type
    }
    if (kind == "json") {
      EXPECT_EQ(got[0]["type"], "WireJson");
      continue;
    }
    for (int f = 0; f < 20; ++f) {
      char name[16];
      std::snprintf(name, sizeof name, "%03d.png", f);
      const cv::Mat a = cv::imread((dir_ / "a" / name).string(), cv::IMREAD_UNCHANGED);
      const cv::Mat b = cv::imread((dir_ / "b" / name).string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(a.empty() || b.empty()) << name;
      ASSERT_EQ(a.size(), b.size());
      ASSERT_EQ(a.type(), b.type());
      const cv::Scalar err = cv::mean(cv::abs(a - b) + cv::abs(b - a));
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(err[ch], c.max_mean_error) << name << " channel " << ch;
    }
  }
}

// An image publisher and a pose subscriber on one topic: the subscriber refuses, naming both.
TEST_F(DdsE2E, MismatchedTypesOnOneTopicAreRefused) {
  const pid_t pub = start(
      "run '" + publisher("", ", wait_for_subscribers: 1, wait_s: 20", 50).string() + "'", "pub");
  const int rc = run("run '" + subscriber("sub", ", message: pose, timeout_s: 30").string() +
                         "' --out '" + (dir_ / "sub_out").string() + "'",
                     "sub");
  EXPECT_EQ(rc, 1) << log("sub");
  const std::string s = log("sub");
  EXPECT_NE(s.find("node 'sub' (dds_subscribe) failed"), std::string::npos) << s;
  EXPECT_NE(s.find("already carries sensor_msgs::msg::dds_::Image_"), std::string::npos) << s;
  EXPECT_NE(s.find("this node uses geometry_msgs::msg::dds_::PoseStamped_"), std::string::npos)
      << s;
  // The publisher sees the pose subscriber too and refuses it, rather than waiting for it.
  EXPECT_EQ(wait(pub, 60), 1) << log("pub");
  EXPECT_NE(log("pub").find("already carries geometry_msgs::msg::dds_::PoseStamped_"),
            std::string::npos)
      << log("pub");
}

// Bad parameters: a graph error at the value (exit 2) or, for ROS_DOMAIN_ID, an open error
// naming the node and the parameter (exit 1).
TEST_F(DdsE2E, BadParametersAreClearErrors) {
  struct Case {
    std::string extra, env, want;
    int code;
  };
  const std::vector<Case> cases = {
      {", domain: 233", "", "domain", 2},
      {", message: video", "", "message", 2},
      {", depth: 0", "", "depth", 2},
      {", domain: -1", "ROS_DOMAIN_ID=banana ",
       "node 'sub': parameter 'domain' is -1 (from ROS_DOMAIN_ID), but ROS_DOMAIN_ID='banana'", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.extra + " " + c.env);
    const fs::path g = subscriber("sub", c.extra + ", timeout_s: 1");
    const int rc =
        run("run '" + g.string() + "' --out '" + (dir_ / "o").string() + "'", "bad", c.env);
    EXPECT_EQ(rc, c.code) << log("bad");
    EXPECT_NE(log("bad").find(c.want), std::string::npos) << log("bad");
    if (c.code == 2) {
      EXPECT_NE(log("bad").find("sub.yaml:"), std::string::npos) << log("bad");
    }
  }
  // A topic ROS 2 would not take: the graph error names the parameter and why.
  const fs::path bad_topic =
      graph("t",
            "nodes:\n  - id: sub\n    type: dds_subscribe\n    params: { topic: 'hand-pose' }\n"
            "  - id: log\n    type: jsonl_writer\n    inputs: { in: sub.out }\n"
            "    params: { path: x.jsonl }\n");
  EXPECT_EQ(run("validate '" + bad_topic.string() + "'", "topic"), 2) << log("topic");
  EXPECT_NE(log("topic").find("topic"), std::string::npos) << log("topic");
  EXPECT_NE(log("topic").find("'hand-pose' has the character '-'"), std::string::npos)
      << log("topic");
}

// `handflow split` reproduces the committed split graphs (apart from the rest graph's rig path,
// which points at the camera graph's output folder) and refuses cuts it cannot make.
TEST_F(DdsE2E, SplitCommandCutsAGraphAtANode) {
  const fs::path a = dir_ / "a.yaml", b = dir_ / "b.yaml";
  ASSERT_EQ(run("split graphs/ng2014_stereo_ar.yaml --at camera --plugin '" +
                    std::string(HANDFLOW_PLUGIN_DIR) + "/dds.so' --out-first '" + a.string() +
                    "' --out-second '" + b.string() + "'",
                "split"),
            0)
      << log("split");
  EXPECT_NE(log("split").find("rt/ng2014_stereo_ar/camera/left: image, reliable, depth 4"),
            std::string::npos)
      << log("split");
  const auto body = [](std::string text) {  // without comments; the rig path as committed
    text = std::regex_replace(text, std::regex("(^|\n)#[^\n]*"), "");
    text = std::regex_replace(text, std::regex("\nplugins: [^\n]*"), "");  // build dir vs ../build
    return std::regex_replace(text, std::regex("\\.\\./ng2014_stereo_ar_dds_camera/"), "");
  };
  EXPECT_EQ(body(read_text(a)), body(read_text(kSrc + "/graphs/ng2014_stereo_ar.dds_camera.yaml")));
  EXPECT_EQ(body(read_text(b)), body(read_text(kSrc + "/graphs/ng2014_stereo_ar.dds_rest.yaml")));

  // The QoS follows the cut edge: a drop_oldest edge with capacity 2 becomes best effort, depth 2,
  // and the subscriber's reader keeps the edge as written.
  const fs::path g =
      graph("qos",
            "nodes:\n  - id: src\n    type: test_source\n    params: { frames: 5 }\n"
            "  - id: show\n    type: identity\n"
            "    inputs: { in: { from: src.image, overflow: drop_oldest, capacity: 2 } }\n"
            "  - id: sink\n    type: null_sink\n    inputs: { in: show.out }\n");
  ASSERT_EQ(run("split '" + g.string() + "' --at src --out-first '" + (dir_ / "q1.yaml").string() +
                    "' --out-second '" + (dir_ / "q2.yaml").string() + "'",
                "qos"),
            0)
      << log("qos");
  EXPECT_NE(log("qos").find("rt/qos/src/image: image, best effort, depth 2"), std::string::npos)
      << log("qos");
  const std::string q2 = read_text(dir_ / "q2.yaml");
  EXPECT_NE(q2.find("{topic: qos/src/image, message: image, reliability: best_effort, depth: 2}"),
            std::string::npos)
      << q2;
  EXPECT_NE(q2.find("inputs: {in: {from: src_image.out, overflow: drop_oldest, capacity: 2}}"),
            std::string::npos)
      << q2;
  EXPECT_EQ(read_text(dir_ / "q1.yaml").find("wait_for_subscribers"), std::string::npos);
  EXPECT_EQ(run("validate '" + (dir_ / "q2.yaml").string() + "'", "q2"), 0) << log("q2");

  // Files that exist are not replaced without --force.
  EXPECT_EQ(run("split graphs/ng2014_stereo_ar.yaml --at camera --out-first '" + a.string() +
                    "' --out-second '" + (dir_ / "c.yaml").string() + "'",
                "exists"),
            2);
  EXPECT_NE(log("exists").find(a.string() + " exists (--force replaces it"), std::string::npos)
      << log("exists");
  EXPECT_FALSE(fs::exists(dir_ / "c.yaml"));
  // At rect_right: contour_right.contour@prev feeds rect_right from the second part.
  EXPECT_EQ(run("split graphs/ng2014_stereo_ar.yaml --at rect_right --out-first '" + a.string() +
                    "' --out-second '" + b.string() + "'",
                "feedback"),
            2);
  EXPECT_NE(log("feedback")
                .find("the feedback edge contour_right.contour@prev -> "
                      "rect_right.track would run from the second part back"),
            std::string::npos)
      << log("feedback");
  // At pose: the HandFramePose reaches ar_render, which needs the C++ type, not its JSON.
  EXPECT_EQ(run("split graphs/ng2014_stereo_ar.yaml --at pose --out-first '" + a.string() +
                    "' --out-second '" + b.string() + "'",
                "type"),
            2);
  EXPECT_NE(log("type").find("the edge pose.pose -> render.pose carries a HandFramePose"),
            std::string::npos)
      << log("type");
  EXPECT_EQ(run("split graphs/ng2014_stereo_ar.yaml --at nowhere", "unknown"), 2);
  EXPECT_NE(log("unknown").find("has no node 'nowhere'"), std::string::npos) << log("unknown");
}

}  // namespace
