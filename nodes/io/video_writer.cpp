#include "nodes/io/video_writer.hpp"

#include <opencv2/videoio.hpp>
#include "core/log.hpp"
#include "core/registry.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgproc.hpp>

namespace hf::nodes {

std::optional<ParamIssue> codec_issue(const std::string& codec, const std::string& path) {
  if (codec.size() != 4 ||
      !std::all_of(codec.begin(), codec.end(), [](char c) { return c >= ' ' && c <= '~'; }))
    return ParamIssue{"codec", "must be a FOURCC of 4 printable characters (MJPG, mp4v, XVID)"};
  // What OpenCV 4.6 with Debian 12's FFmpeg opens for writing, measured per container (every
  // pair opened and written): each codec with the containers it cannot go in.
  struct Known {
    const char* codec;
    const char* not_in;
  };
  static constexpr Known kKnown[] = {
      {"MJPG", ".webm"},      {"XVID", ".webm"},      {"DIVX", ".webm"},
      {"DX50", ".webm"},      {"FMP4", ".webm"},      {"MP4V", ".webm"},
      {"AVC1", ".webm"},      {"H264", ".webm"},      {"X264", ".webm"},
      {"HEV1", ".webm"},      {"HEVC", ".webm"},      {"MJ2C", ".webm"},
      {"PNG ", ".webm"},      {"MPEG", ".mov .webm"}, {"I420", ".mp4 .webm"},
      {"IYUV", ".mp4 .webm"}, {"FFV1", ".mp4 .webm"}, {"WMV2", ".mp4 .webm"},
      {"FLV1", ".mp4 .webm"}, {"THEO", ".mp4 .webm"}, {"HFYU", ".mp4 .webm"},
      {"VP80", ".mp4 .mov"},  {"VP90", ".mov"},       {"VP09", ".mov"}};
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".avi" && ext != ".mp4" && ext != ".mkv" && ext != ".mov" && ext != ".webm")
    return ParamIssue{"path",
                      "must end in .avi, .mp4, .mkv, .mov or .webm (the containers video "
                      "files are written in), not '" +
                          ext + "'"};
  std::string upper = codec;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const Known& k : kKnown) {
    if (upper != k.codec) continue;
    if (std::string(k.not_in).find(ext) != std::string::npos)
      return ParamIssue{"codec", "cannot be written into a " + ext + " file (" + k.codec +
                                     " does not go in " + k.not_in + ")"};
    return std::nullopt;
  }
  std::string known;
  for (const Known& k : kKnown) known += std::string(known.empty() ? "" : ", ") + k.codec;
  return ParamIssue{"codec", "is no codec this build can write; known: " + known};
}

NodeSpec VideoWriter::spec() {
  return SpecBuilder<VideoWriter>("video_writer", "io")
      .summary("Writes images to a video file; it appears under its name when the stream ends.")
      .input<cv::Mat>("image", "8UC3 or 8UC1 frame; empty packets are skipped", {"8UC3", "8UC1"})
      .path(&Params::path, "path", "output video (.avi with MJPG; .mp4 with mp4v)",
            PathRole::output)
      .param(&Params::fps, "fps", "frame rate written into the file", 0.1, 1000)
      .param(&Params::codec, "codec", "FOURCC of the codec, e.g. MJPG, mp4v, XVID")
      .check([](const Params& p) { return codec_issue(p.codec, p.path); })
      .example(
          "- id: video\n  type: video_writer\n  inputs: { image: render.overlay }\n  params: { "
          "path: overlay.avi }")
      .build();
}

void VideoWriter::open(const NodeEnv& env) {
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
  log().info("wrote {} ({} frames)", file_.final_path().string(), written_);
}

HF_REGISTER_NODE(VideoWriter)

}  // namespace hf::nodes
