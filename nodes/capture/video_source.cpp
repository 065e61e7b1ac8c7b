#include "nodes/capture/video_source.hpp"
#include "core/registry.hpp"
#include "nodes/capture/image_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio/registry.hpp>

#include "core/log.hpp"
#include "nodes/capture/url_diagnosis.hpp"

namespace hf::nodes {
namespace {
bool is_device_index(const std::string& s) {
  return !s.empty() && s.size() <= 3 && std::all_of(s.begin(), s.end(), ::isdigit);
}
bool is_url(const std::string& s) {
  return s.find("://") != std::string::npos;
}
bool is_gst(const std::string& s) {
  return s.rfind("gst:", 0) == 0;
}
// /dev/video0, /dev/v4l/by-id/...: a V4L2 camera.
bool is_v4l2_device(const std::string& s) {
  return s.rfind("/dev/video", 0) == 0 || s.rfind("/dev/v4l/", 0) == 0;
}
// A GStreamer pipeline that starts at a live element (a camera, a network stream) is live; one
// that plays a file or a test pattern is read at the graph's pace like a file.
bool gst_is_live(const std::string& pipeline) {
  for (const char* e : {"v4l2src", "libcamerasrc", "rtspsrc", "souphttpsrc", "udpsrc",
                        "tcpclientsrc", "nvarguscamerasrc", "is-live=true"})
    if (pipeline.find(e) != std::string::npos) return true;
  return false;
}
constexpr int kUrlOpenTimeoutMs = 10000, kUrlReadTimeoutMs = 5000;
bool is_glob(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}
}  // namespace

NodeSpec VideoSource::spec() {
  return SpecBuilder<VideoSource>("video_source", "capture")
      .summary(
          "Frames from a video file, an image-sequence glob, a camera index or a URL "
          "(cv::VideoCapture); "
          "cameras and URLs are live sources (drop_oldest).")
      .output<cv::Mat>("image", "8UC3 BGR frame", {"8UC3"})
      .path(&Params::uri, "uri",
            "video file, image glob (frames/*.png), camera (0, /dev/video0), URL, or "
            "gst:PIPELINE ending in appsink",
            PathRole::input)
      .param(&Params::fps, "fps",
             "media frame rate for image sequences and files that report none; the rate "
             "requested from a camera",
             0.001, 1e4)
      .param(&Params::frames, "frames", "stop after this many frames (-1 = all)", -1, 1e12)
      .param(&Params::loop, "loop", "restart a file or sequence at its end (until `frames`)")
      .param(&Params::width, "width", "camera: requested width (0 = default)", 0, 16384)
      .param(&Params::height, "height", "camera: requested height (0 = default)", 0, 16384)
      .param(&Params::fourcc, "fourcc",
             "camera: requested pixel format, 4 characters (MJPG, YUYV; \"\" = default)")
      .choice(&Params::live, "live",
              "live semantics (drop_oldest, capture-time media clock): auto = cameras, network "
              "URLs and GStreamer pipelines from a live element",
              {"auto", "yes", "no"})
      .example(
          "- id: camera\n  type: video_source\n  params: { uri: "
          "\"${HANDFLOW_DATA:-../shared/data}/opencv-samples/tree.avi\" }")
      .check([](const Params& p) -> std::optional<ParamIssue> {
        if (!p.fourcc.empty() && p.fourcc.size() != 4)
          return ParamIssue{"fourcc", "must be 4 characters (e.g. MJPG, YUYV) or empty"};
        if (is_gst(p.uri) && p.uri.find("appsink") == std::string::npos)
          return ParamIssue{"uri",
                            "a gst: pipeline must end in appsink (... ! videoconvert ! "
                            "appsink)"};
        return std::nullopt;
      })
      .build();
}

VideoSource::VideoSource(const Params& p) : p_(p) {
  const bool automatic = is_device_index(p_.uri) || is_v4l2_device(p_.uri) ||
                         (is_url(p_.uri) && p_.uri.rfind("file://", 0) != 0) ||
                         (is_gst(p_.uri) && gst_is_live(p_.uri));
  live_ = p_.live == "yes" || (p_.live == "auto" && automatic);
}

void VideoSource::request_camera_mode() {
  if (!p_.fourcc.empty())
    cap_.set(cv::CAP_PROP_FOURCC,
             cv::VideoWriter::fourcc(p_.fourcc[0], p_.fourcc[1], p_.fourcc[2], p_.fourcc[3]));
  if (p_.width) cap_.set(cv::CAP_PROP_FRAME_WIDTH, p_.width);
  if (p_.height) cap_.set(cv::CAP_PROP_FRAME_HEIGHT, p_.height);
  cap_.set(cv::CAP_PROP_FPS, p_.fps);
  log().info("camera '{}': {}x{} at {} fps (asked {}x{} at {})", p_.uri,
             cap_.get(cv::CAP_PROP_FRAME_WIDTH), cap_.get(cv::CAP_PROP_FRAME_HEIGHT),
             cap_.get(cv::CAP_PROP_FPS), p_.width, p_.height, p_.fps);
}

void VideoSource::open(const NodeEnv&) {
  if (p_.uri.empty())
    throw RuntimeError("no 'uri' given (a video file, image glob, device index or URL)");
  if (is_glob(p_.uri)) {
    std::vector<cv::String> found;
    const auto dir = std::filesystem::path(p_.uri).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
      throw RuntimeError("no files match '" + p_.uri + "': no folder '" + dir.string() + "'");
    cv::glob(p_.uri, found, false);
    files_.assign(found.begin(), found.end());
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw RuntimeError("no files match '" + p_.uri + "'");
    return;
  }
  if (is_device_index(p_.uri) || is_v4l2_device(p_.uri)) {
    if (is_v4l2_device(p_.uri) && !std::filesystem::exists(p_.uri))
      throw RuntimeError("no camera '" + p_.uri + "' (ls /dev/video* lists the cameras)");
    if (is_v4l2_device(p_.uri) && ::access(p_.uri.c_str(), R_OK | W_OK) != 0)
      throw RuntimeError("camera '" + p_.uri + "': " + std::strerror(errno) +
                         " (is the user in the 'video' group?)");
    const bool opened =
        is_v4l2_device(p_.uri) ? cap_.open(p_.uri, cv::CAP_V4L2) : cap_.open(std::stoi(p_.uri));
    if (!opened)
      throw RuntimeError("cannot open camera " + p_.uri + " (no such device, or it is busy)");
    request_camera_mode();
  } else if (is_gst(p_.uri)) {
    if (!cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER))
      throw RuntimeError("this OpenCV has no GStreamer backend for '" + p_.uri + "'");
    if (!cap_.open(p_.uri.substr(4), cv::CAP_GSTREAMER))
      throw RuntimeError("cannot open GStreamer pipeline '" + p_.uri.substr(4) +
                         "' (GStreamer says why: gst-launch-1.0 the same pipeline with fakesink "
                         "for appsink; gst-inspect-1.0 lists the elements installed)");
  } else {
    if (!is_url(p_.uri)) {
      const auto st = std::filesystem::status(p_.uri);
      if (!std::filesystem::exists(st)) throw RuntimeError("no such file: '" + p_.uri + "'");
      // A FIFO or socket would block open() until a writer appears (no Ctrl-C gets through);
      // a folder is no video. Regular files and devices (/dev/video0) are read.
      if (std::filesystem::is_fifo(st) || std::filesystem::is_socket(st) ||
          std::filesystem::is_directory(st))
        throw RuntimeError("'" + p_.uri + "' is a " +
                           (std::filesystem::is_directory(st) ? std::string("folder")
                                                              : std::string("FIFO or socket")) +
                           ", not a video file (for a folder of images give a glob: '" + p_.uri +
                           "/*.png')");
    }
    // A URL that does not answer, or a stream that stalls, ends within seconds instead of
    // blocking the capture thread (and a Ctrl-C) for as long as the network stack waits.
    const std::vector<int> timeouts = {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, kUrlOpenTimeoutMs,
                                       cv::CAP_PROP_READ_TIMEOUT_MSEC, kUrlReadTimeoutMs};
    const bool opened =
        is_url(p_.uri) ? cap_.open(p_.uri, cv::CAP_FFMPEG, timeouts) : cap_.open(p_.uri);
    if (!opened)
      throw RuntimeError("cannot open video '" + p_.uri + "': " +
                         (is_url(p_.uri) && p_.uri.rfind("file://", 0) != 0
                              ? diagnose_url(p_.uri)
                              : "unknown format or codec"));
  }
  file_fps_ = cap_.get(cv::CAP_PROP_FPS);
  const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
  file_frames_ = live_ || n <= 0 ? -1 : static_cast<int64_t>(n);
}

// A live stream's media time: the stream's own clock where it has one that runs forwards;
// else (an MJPEG-over-HTTP stream such as the ESP32 camera's reports -3.7e20 ms) the time since
// the first frame was captured, so that time-based nodes (swipe_detector's windows) still work.
double VideoSource::live_time(double stream_s) {
  const auto now = std::chrono::steady_clock::now();
  if (next_ == 0) {
    first_capture_ = now;
    stream_clock_ = std::isfinite(stream_s) && stream_s >= 0;
    last_stream_s_ = stream_s;
  } else if (stream_clock_ && !(std::isfinite(stream_s) && stream_s > last_stream_s_)) {
    stream_clock_ = false;  // a clock that stands still or runs back is no clock
  }
  if (stream_clock_) {
    last_stream_s_ = stream_s;
    return stream_s;
  }
  return std::chrono::duration<double>(now - first_capture_).count();
}

void VideoSource::reset() {
  next_ = 0;
  skipped_ = 0;
  read_in_pass_ = 0;
  if (!files_.empty() || live_) return;
  cap_.set(cv::CAP_PROP_POS_FRAMES, 0);
}

int64_t VideoSource::expected_frames() const {
  const int64_t n = files_.empty() ? file_frames_ : static_cast<int64_t>(files_.size());
  if (p_.frames >= 0) return (n < 0 || p_.loop) ? p_.frames : std::min(p_.frames, n);
  return p_.loop ? -1 : n;
}

void VideoSource::process(ProcessContext& ctx) {
  if (p_.frames >= 0 && next_ >= p_.frames) return ctx.end_of_stream();
  cv::Mat frame;
  double t = next_ / (file_fps_ > 0 ? file_fps_ : p_.fps);
  if (!files_.empty()) {
    // A corrupt image is left out (reported; --strict: an error) and the next one read instead.
    for (size_t corrupt = 0; frame.empty(); ++corrupt, ++skipped_) {
      size_t i = static_cast<size_t>(next_ + skipped_);
      if (i >= files_.size()) {
        if (!p_.loop) return ctx.end_of_stream();
        i %= files_.size();
      }
      if (corrupt == files_.size())
        throw RuntimeError("every image matching '" + p_.uri + "' is corrupt");
      std::string problem;
      frame = read_image_file(files_[i], cv::IMREAD_COLOR, problem);
      if (frame.empty()) {
        ctx.corrupt_input("image '" + files_[i] + "': " + problem);
        continue;
      }
      break;
    }
    t = next_ / p_.fps;
  } else {
    if (!cap_.read(frame) || frame.empty()) {
      // A file that ends before the frame count its container gives was cut short, or frames in
      // it did not decode (FFmpeg skips them): the run would silently lack them.
      if (!live_ && file_frames_ > 0 && read_in_pass_ < file_frames_)
        ctx.corrupt_input("video '" + p_.uri + "': ended after " + std::to_string(read_in_pass_) +
                          " of its " + std::to_string(file_frames_) +
                          " frames (truncated, or frames that did not decode)");
      read_in_pass_ = 0;
      if (!p_.loop || live_ || next_ == 0) return ctx.end_of_stream();
      cap_.set(cv::CAP_PROP_POS_FRAMES, 0);
      if (!cap_.read(frame) || frame.empty()) return ctx.end_of_stream();
    }
    ++read_in_pass_;
    if (live_) t = live_time(cap_.get(cv::CAP_PROP_POS_MSEC) / 1000.0);
  }
  if (frame.type() == CV_8UC1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
  if (frame.type() == CV_8UC4) cv::cvtColor(frame, frame, cv::COLOR_BGRA2BGR);
  ctx.set_media_time(t);
  ctx.emit("image", std::move(frame));
  ++next_;
}

HF_REGISTER_NODE(VideoSource)

}  // namespace hf::nodes
