#include "nodes/synth/fakenect_dump.hpp"

#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include "nodes/capture/kinect_raw_depth.hpp"

namespace hf::synth {

namespace {
// libfreenect's freenect_raw_tilt_state, spelled out so this library needs no libfreenect.
struct RawTiltState {
  int16_t accelerometer_x, accelerometer_y, accelerometer_z;
  int8_t tilt_angle;
  int tilt_status;  // freenect_tilt_status_code (an enum: int)
};
constexpr int16_t kCountsPerG = 819;  // FREENECT_COUNTS_PER_G
constexpr int kWidth = 640, kHeight = 480;
}  // namespace

FakenectDump::FakenectDump(const std::filesystem::path& dir, double fps) : dir_(dir), fps_(fps) {
  std::filesystem::create_directories(dir_);
  index_.open(dir_ / "INDEX.txt");
  if (!index_) throw std::runtime_error("cannot write " + (dir_ / "INDEX.txt").string());
}

void FakenectDump::write_file(const std::string& name, const std::string& header, const void* data,
                              size_t bytes) {
  const auto path = dir_ / name;
  std::ofstream out(path, std::ios::binary);
  out << header;
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out) throw std::runtime_error("cannot write " + path.string());
  index_ << name << "\n";
  if (!index_) throw std::runtime_error("cannot write " + (dir_ / "INDEX.txt").string());
}

void FakenectDump::write(int64_t frame, const cv::Mat& color, const cv::Mat& depth) {
  if (color.cols != kWidth || color.rows != kHeight || color.type() != CV_8UC3 ||
      depth.size() != color.size() || depth.type() != CV_16UC1)
    throw std::runtime_error("fakenect plays 640x480 RGB and 16-bit depth only; got colour " +
                             std::to_string(color.cols) + "x" + std::to_string(color.rows));
  const double t = kStartS + static_cast<double>(frame) / fps_;
  // The device clock at 60 MHz, wrapping at 2^32 as the Kinect's does.
  const auto ts = static_cast<uint32_t>(
      static_cast<uint64_t>(std::llround(static_cast<double>(frame) * 60e6 / fps_)) & 0xffffffffu);
  char stem[64];
  cv::Mat rgb;
  cv::cvtColor(color, rgb, cv::COLOR_BGR2RGB);
  std::snprintf(stem, sizeof stem, "r-%.6f-%u.ppm", t, ts);
  write_file(stem, "P6 640 480 255\n", rgb.data, rgb.total() * rgb.elemSize());
  cv::Mat raw(depth.size(), CV_16UC1);
  for (int y = 0; y < depth.rows; ++y) {
    const auto* in = depth.ptr<uint16_t>(y);
    auto* out = raw.ptr<uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x) out[x] = kinect::mm_to_raw(in[x]);
  }
  std::snprintf(stem, sizeof stem, "d-%.6f-%u.pgm", t, ts);
  write_file(stem, "P5 640 480 65535\n", raw.data, raw.total() * raw.elemSize());
  const RawTiltState tilt{0, static_cast<int16_t>(-kCountsPerG), 0, 0, 0};
  std::snprintf(stem, sizeof stem, "a-%.6f-%u.dump", t, ts);
  write_file(stem, "", &tilt, sizeof tilt);
}

}  // namespace hf::synth
