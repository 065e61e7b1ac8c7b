// video_writer: writes its image input to a video file (opened at the first frame, so the size
// comes from the data). Empty packets are skipped. The file appears under its name at close.
//
// Inputs: image (Mat 8UC3 or 8UC1)
// Parameters: path (relative paths resolve under the run's output folder), fps, codec (FOURCC)
//
//   - id: video
//     type: video_writer
//     inputs: { image: render.overlay }
//     params: { path: overlay.avi, fps: 30 }
#pragma once

#include <opencv2/videoio.hpp>
#include <optional>
#include <string>

#include "core/mat.hpp"
#include "nodes/io/staged_file.hpp"

namespace hf::nodes {

// What is wrong with writing `codec` into a file named `path` (a FOURCC of 4 printable
// characters, one this build's FFmpeg writes, into a container that takes it), or nullopt.
std::optional<ParamIssue> codec_issue(const std::string& codec, const std::string& path);

struct VideoWriterParams {
  std::string path = "video.avi";
  double fps = 30;
  std::string codec = "MJPG";
};

class VideoWriter final : public Node {
 public:
  using Params = VideoWriterParams;
  static NodeSpec spec();
  explicit VideoWriter(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  int64_t frames_written() const { return written_; }

 private:
  Params p_;
  StagedFile file_;
  cv::VideoWriter writer_;
  cv::Size size_;
  int64_t written_ = 0;
};

}  // namespace hf::nodes
