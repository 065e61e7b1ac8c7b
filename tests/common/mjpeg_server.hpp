// A local MJPEG-over-HTTP server like the ESP32 camera's (CameraWebServer's `/stream`: one
// `multipart/x-mixed-replace` response, a JPEG per part), for tests and benchmarks of live
// inputs. It serves one client, the given JPEG frames at `fps` (0: as fast as the socket takes
// them), then closes the connection.
//
//   MjpegServer server(jpegs, 30);
//   // video_source uri: server.url()
//   server.wait();  // every frame sent (or the client went away)
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace hf::test {

class MjpegServer {
 public:
  MjpegServer(std::vector<std::vector<uchar>> jpegs, double fps) : jpegs_(std::move(jpegs)) {
    period_ = fps > 0 ? std::chrono::duration<double>(1 / fps) : std::chrono::duration<double>(0);
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) throw std::runtime_error("MjpegServer: socket() failed");
    const int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    socklen_t len = sizeof a;
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd_, 1) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0)
      throw std::runtime_error("MjpegServer: cannot listen on 127.0.0.1");
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~MjpegServer() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    ::close(fd_);
  }
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;

  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/stream"; }
  // Frames written to the client in full.
  int sent() const { return sent_.load(); }
  // Blocks until every frame was sent or the client went away.
  void wait() {
    if (thread_.joinable()) thread_.join();
  }

  // The frames of a video file as JPEGs (quality 90, as the ESP32 firmware's default range).
  static std::vector<std::vector<uchar>> jpegs_of(const std::string& video, int max_frames = -1) {
    cv::VideoCapture cap(video);
    if (!cap.isOpened()) throw std::runtime_error("MjpegServer: cannot open " + video);
    std::vector<std::vector<uchar>> out;
    cv::Mat f;
    while ((max_frames < 0 || static_cast<int>(out.size()) < max_frames) && cap.read(f)) {
      out.emplace_back();
      cv::imencode(".jpg", f, out.back(), {cv::IMWRITE_JPEG_QUALITY, 90});
    }
    return out;
  }

 private:
  static constexpr const char* kBoundary = "123456789000000000000987654321";

  bool send_all(int c, const void* data, size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0 && !stop_) {
      const ssize_t k = ::send(c, p, n, MSG_NOSIGNAL);
      if (k <= 0) return false;
      p += k, n -= static_cast<size_t>(k);
    }
    return n == 0;
  }

  void serve() {
    pollfd pf{fd_, POLLIN, 0};
    while (!stop_ && ::poll(&pf, 1, 100) == 0) {
    }
    if (stop_) return;
    const int c = ::accept(fd_, nullptr, nullptr);
    if (c < 0) return;
    char req[4096];
    (void)::recv(c, req, sizeof req, 0);  // the GET line and headers; any path is the stream
    const std::string head = std::string(
                                 "HTTP/1.1 200 OK\r\nContent-Type: multipart/x-mixed-replace;"
                                 "boundary=") +
                             kBoundary + "\r\nAccess-Control-Allow-Origin: *\r\n\r\n";
    bool ok = send_all(c, head.data(), head.size());
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; ok && i < jpegs_.size() && !stop_; ++i) {
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             period_ * static_cast<double>(i)));
      const std::string part =
          std::string("\r\n--") + kBoundary +
          "\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(jpegs_[i].size()) +
          "\r\n\r\n";
      ok = send_all(c, part.data(), part.size()) && send_all(c, jpegs_[i].data(), jpegs_[i].size());
      if (ok) ++sent_;
    }
    ::shutdown(c, SHUT_RDWR);
    ::close(c);
  }

  std::vector<std::vector<uchar>> jpegs_;
  std::chrono::duration<double> period_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> sent_{0};
  std::thread thread_;
};

}  // namespace hf::test
