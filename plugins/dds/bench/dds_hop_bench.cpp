// The added latency and the throughput of one DDS hop for a 640x480 BGR image on loopback
// (benchmarks/README.md, "DDS"): this program forks a subscriber process, then publishes
// `--frames` images the way dds_publish does (sensor_msgs/Image, or CompressedImage for --jpeg,
// encoded per frame), first paced at --fps (latency: send to received-and-decoded, each sample's
// header stamp against the subscriber's clock; one host, one clock), then as fast as the
// reliable writer is let (throughput). The subscriber decodes every sample into a cv::Mat as
// dds_subscribe does and prints p50/p99 and frames/s. Run with CYCLONEDDS_URI set to
// plugins/dds/cyclonedds_loopback.xml.
//
//   dds_hop_bench [--frames N] [--fps F] [--jpeg] [--domain D]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "plugins/dds/dds_common.hpp"

using namespace hf::dds;

namespace {

struct Options {
  int frames = 2000, fps = 100, domain = 77;
  bool jpeg = false;
};

Entity make_topic(dds_entity_t pp, bool jpeg) {
  return Entity(check_rc(dds_create_topic(pp, descriptor(jpeg ? Kind::compressed : Kind::image),
                                          "rt/bench/image", nullptr, nullptr),
                         "topic"));
}

dds_qos_t* reliable_qos(bool reader) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  if (reader) {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_resource_limits(q, 4, DDS_LENGTH_UNLIMITED, 4);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_resource_limits(q, 4, DDS_LENGTH_UNLIMITED, 4);
  }
  return q;
}

int subscriber(const Options& o) {
  auto pp = participant(static_cast<uint32_t>(o.domain));
  Entity topic = make_topic(pp->get(), o.jpeg);
  dds_qos_t* q = reliable_qos(true);
  Entity reader(check_rc(dds_create_reader(pp->get(), topic.get(), q, nullptr), "reader"));
  dds_delete_qos(q);
  Entity ws(check_rc(dds_create_waitset(pp->get()), "waitset"));
  Entity rc(check_rc(dds_create_readcondition(reader.get(), DDS_ANY_STATE), "cond"));
  dds_waitset_attach(ws.get(), rc.get(), 0);
  std::vector<double> lat;
  int64_t got = 0, t_first = 0, t_last = 0, lost = 0, expect = 0;
  const int total = 2 * o.frames;
  while (got < total) {
    void* s[1] = {nullptr};
    dds_sample_info_t info;
    const int n = dds_take(reader.get(), s, &info, 1, 1);
    if (n <= 0) {
      if (dds_waitset_wait(ws.get(), nullptr, 0, DDS_SECS(10)) == 0) break;
      continue;
    }
    if (info.valid_data) {
      Stamp st;
      cv::Mat m;
      if (o.jpeg) {
        const auto& msg = *static_cast<const sensor_msgs_msg_dds__CompressedImage_*>(s[0]);
        st = read_header(msg.header);
        m = cv::imdecode(cv::Mat(1, static_cast<int>(msg.data._length), CV_8UC1, msg.data._buffer),
                         cv::IMREAD_UNCHANGED);
      } else {
        const auto& msg = *static_cast<const sensor_msgs_msg_dds__Image_*>(s[0]);
        st = read_header(msg.header);
        m.create(static_cast<int>(msg.height), static_cast<int>(msg.width), CV_8UC3);
        std::memcpy(m.data, msg.data._buffer, msg.data._length);
      }
      const int64_t now = wall_now_ns();
      lost += st.frame - expect;
      expect = st.frame + 1;
      if (st.frame < o.frames) {
        lat.push_back((now - st.wall_ns) * 1e-6);
      } else {
        if (t_first == 0) t_first = now;
        t_last = now;
      }
      ++got;
    }
    dds_return_loan(reader.get(), s, n);
  }
  std::sort(lat.begin(), lat.end());
  const auto pct = [&](double p) { return lat.empty() ? 0.0 : lat[size_t(p * (lat.size() - 1))]; };
  const double secs = (t_last - t_first) * 1e-9;
  std::printf(
      "%s 640x480 BGR: %lld received, %lld lost; latency p50 %.3f ms, p99 %.3f ms (%zu "
      "paced at %d fps); throughput %.1f frames/s (%d unpaced)\n",
      o.jpeg ? "jpeg" : "raw", static_cast<long long>(got), static_cast<long long>(lost), pct(0.5),
      pct(0.99), lat.size(), o.fps, secs > 0 ? (o.frames - 1) / secs : 0.0, o.frames);
  std::fflush(stdout);
  return got == total && lost == 0 ? 0 : 1;
}

int publisher(const Options& o) {
  auto pp = participant(static_cast<uint32_t>(o.domain));
  Entity topic = make_topic(pp->get(), o.jpeg);
  dds_qos_t* q = reliable_qos(false);
  Entity writer(check_rc(dds_create_writer(pp->get(), topic.get(), q, nullptr), "writer"));
  dds_delete_qos(q);
  for (;;) {  // wait for the subscriber
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(writer.get(), &st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  cv::Mat img(480, 640, CV_8UC3);
  cv::randu(img, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(9, 9), 3);  // a camera-like picture for the JPEG variant
  const auto period = std::chrono::nanoseconds(1'000'000'000 / o.fps);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < 2 * o.frames; ++i) {
    if (i < o.frames) {
      std::this_thread::sleep_until(next);
      next += period;
    }
    img.at<cv::Vec3b>(i % 480, 0)[0] = static_cast<uchar>(i);  // a different frame each time
    hf::Timestamp ts{i, steady_now_ns(), i / 30.0};
    if (o.jpeg) {
      sensor_msgs_msg_dds__CompressedImage_ msg{};
      fill_header(msg.header, ts, "bench");
      std::vector<uchar> bytes;
      cv::imencode(".jpg", img, bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
      msg.format = const_cast<char*>("bgr8; jpeg compressed bgr8");
      msg.data._buffer = bytes.data();
      msg.data._length = msg.data._maximum = static_cast<uint32_t>(bytes.size());
      check_rc(dds_write(writer.get(), &msg), "write");
      free_header(msg.header);
    } else {
      sensor_msgs_msg_dds__Image_ msg{};
      fill_header(msg.header, ts, "bench");
      msg.height = 480, msg.width = 640, msg.step = 640 * 3;
      msg.encoding = const_cast<char*>("bgr8");
      msg.data._buffer = img.data;
      msg.data._length = msg.data._maximum = 640 * 480 * 3;
      check_rc(dds_write(writer.get(), &msg), "write");
      free_header(msg.header);
    }
  }
  dds_wait_for_acks(writer.get(), DDS_SECS(10));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--jpeg")
      o.jpeg = true;
    else if (a == "--frames" && i + 1 < argc)
      o.frames = std::atoi(argv[++i]);
    else if (a == "--fps" && i + 1 < argc)
      o.fps = std::atoi(argv[++i]);
    else if (a == "--domain" && i + 1 < argc)
      o.domain = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: dds_hop_bench [--frames N] [--fps F] [--jpeg] [--domain D]\n");
      return 2;
    }
  }
  if (o.frames < 2 || o.fps < 1 || o.domain < 0 || o.domain > 232) {
    std::fprintf(stderr, "dds_hop_bench: --frames >= 2, --fps >= 1, --domain in [0, 232]\n");
    return 2;
  }
  const pid_t child = fork();
  if (child == 0) _exit(subscriber(o));
  const int pub = publisher(o);
  int status = 0;
  waitpid(child, &status, 0);
  return pub != 0 ? pub : (WIFEXITED(status) ? WEXITSTATUS(status) : 1);
}
