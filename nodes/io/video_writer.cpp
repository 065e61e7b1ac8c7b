#include "nodes/io/video_writer.hpp"

#include <opencv2/videoio.hpp>
#include "core/registry.hpp"

#include <opencv2/imgproc.hpp>

namespace hf::nodes {

NodeSpec VideoWriter::spec() {
  return SpecBuilder<VideoWriter>("video_writer", "io")
      .summary("Writes images to a video file; it appears under its name when the stream ends.")
      .input<cv::Mat>("image", "8UC3 or 8UC1 frame; empty packets are skipped")
      .path(&Params::path, "path", "output video (.avi with MJPG; .mp4 with mp4v)",
            PathRole::output)
      .param(&Params::fps, "fps", "frame rate written into the file", 0.1, 1000)
      .param(&Params::codec, "codec", "FOURCC of the codec, e.g. MJPG, mp4v, XVID")
      .example(
          "- id: video\n  type: video_writer\n  inputs: { image: render.overlay }\n  params: { "
          "path: overlay.avi }")
      .build();
}

void VideoWriter::open(const NodeEnv& env) {
  if (p_.codec.size() != 4)
    throw RuntimeError("codec must be a 4-character FOURCC, got '" + p_.codec + "'");
  file_ = StagedFile(env.output_path(p_.path));
}

void VideoWriter::process(ProcessContext& ctx) {
  const cv::Mat* img = ctx.get<cv::Mat>("image");
  if (!img || img->empty()) return;
  if (img->type() != CV_8UC3 && img->type() != CV_8UC1)
    throw RuntimeError("input 'image': expected an 8UC3 or 8UC1 image, got " + describe_mat(*img));
  if (!writer_.isOpened()) {
    size_ = img->size();
    const auto& c = p_.codec;
    file_.create_for_library();
    if (!writer_.open(file_.staging().string(), cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]),
                      p_.fps, size_, true))
      throw RuntimeError("cannot open video '" + file_.final_path().string() +
                         "' for writing with codec " + c);
  }
  if (img->size() != size_)
    throw RuntimeError("input 'image': frame size changed from " + std::to_string(size_.width) +
                       "x" + std::to_string(size_.height) + " to " + describe_mat(*img));
  if (img->type() == CV_8UC1) {
    cv::Mat bgr;
    cv::cvtColor(*img, bgr, cv::COLOR_GRAY2BGR);
    writer_.write(bgr);
  } else {
    writer_.write(*img);
  }
  ++written_;
}

void VideoWriter::close() {
  if (!writer_.isOpened()) return;
  writer_.release();
  // OpenCV reports no failed write (a full disk leaves a short file without an index): the file
  // must read back with every frame written before it is renamed into place.
  cv::VideoCapture check(file_.staging().string());
  const double frames = check.isOpened() ? check.get(cv::CAP_PROP_FRAME_COUNT) : -1;
  if (static_cast<int64_t>(frames) != written_)
    throw RuntimeError(file_.failure(
        std::to_string(written_) + " frames written, " +
        (frames < 0 ? std::string("the file does not open")
                    : std::to_string(static_cast<int64_t>(frames)) + " in the file: disk full?")));
  file_.commit();
}

HF_REGISTER_NODE(VideoWriter)

}  // namespace hf::nodes
