// video_source: frames from a video file, an image sequence (a glob such as
// `frames/*.png`), a camera (a device index "0", or a V4L2 device "/dev/video0"), a URL (rtsp://,
// http://) or a GStreamer pipeline ("gst:videotestsrc ! videoconvert ! appsink"), via
// cv::VideoCapture. Cameras, URLs and pipelines from a live element are live (`live: auto`): the
// scheduler drops the oldest frames when the graph is behind (override with `overflow: block` on
// the node). A live frame's media time is the device's or stream's own clock when it has one
// that runs forwards (V4L2 buffer timestamps), else the time since the first frame was captured
// (MJPEG over HTTP).
// A corrupt image of a sequence (truncated, undecodable) is left out and a file that ends before
// its container's frame count is reported, both as corrupt inputs (counted in the run summary;
// --strict: an error).
//
// Outputs: image (Mat 8UC3)
// Parameters: uri, fps (media time of image sequences and files that report none), frames
//   (stop after this many; -1 = all), loop (restart a file at its end), width/height/fourcc and
//   fps (request a camera mode; 0 / "" = its default), live (auto, yes, no)
//
//   - id: camera
//     type: video_source
//     params: { uri: "${HANDFLOW_DATA:-../shared/data}/opencv-samples/tree.avi" }
#pragma once

#include <chrono>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/mat.hpp"

namespace hf::nodes {

struct VideoSourceParams {
  std::string uri;
  double fps = 30;
  int64_t frames = -1;
  bool loop = false;
  int width = 0;
  int height = 0;
  std::string fourcc;
  std::string live = "auto";
};

class VideoSource final : public Node {
 public:
  using Params = VideoSourceParams;
  static NodeSpec spec();
  explicit VideoSource(const Params& p);
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override { cap_.release(); }
  void reset() override;
  bool live() const override { return live_; }
  int64_t expected_frames() const override;

 private:
  Params p_;
  bool live_ = false;
  std::vector<std::string> files_;  // an image sequence
  cv::VideoCapture cap_;
  int64_t next_ = 0;
  int64_t skipped_ = 0;       // corrupt images of the sequence left out so far
  int64_t read_in_pass_ = 0;  // frames read from the file since its start (a loop restarts it)
  double file_fps_ = 0;
  int64_t file_frames_ = -1;
  void request_camera_mode();  // fourcc, width, height, fps
  // Live streams: see live_time().
  double live_time(double stream_s);
  std::chrono::steady_clock::time_point first_capture_;
  bool stream_clock_ = false;
  double last_stream_s_ = 0;
};

}  // namespace hf::nodes
