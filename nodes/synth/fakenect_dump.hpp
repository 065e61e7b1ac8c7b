// A fakenect recording of synthetic RGB-D frames (`handflow render-dataset rgbd SEQ DIR --format
// fakenect`), as libfreenect's `fakenect-record` writes one and the fakenect replay library
// (LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/fakenect, FAKENECT_PATH=DIR) plays it back:
//   INDEX.txt                       the file names below, one a line, in playback order
//   r-<time>-<ts>.ppm               "P6 640 480 255\n" + RGB bytes
//   d-<time>-<ts>.pgm               "P5 640 480 65535\n" + raw 11-bit depth, uint16 host order
//                                   (fakenect copies the bytes as they are; 2047 = no reading)
//   a-<time>-<ts>.dump              a freenect_raw_tilt_state (level, 1 g on y, tilt 0)
// <time> is the recording time in seconds (fakenect sleeps the differences: frame n at
// kStartS + n / fps), <ts> the device timestamp in 60 MHz ticks (kinect::kTicksPerSecond).
// Depth is the renderer's registered depth in mm encoded with hf::kinect::mm_to_raw, so the
// plugin's raw -> mm conversion is what the replay exercises.
#pragma once

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

namespace hf::synth {

class FakenectDump {
 public:
  static constexpr double kStartS = 1.0;
  FakenectDump(const std::filesystem::path& dir, double fps);
  // color: 8UC3 BGR 640x480; depth: 16UC1 mm 640x480 (0 = no reading), registered to color.
  void write(int64_t frame, const cv::Mat& color, const cv::Mat& depth);

 private:
  std::filesystem::path dir_;
  double fps_;
  std::ofstream index_;
  void write_file(const std::string& name, const std::string& header, const void* data,
                  size_t bytes);
};

}  // namespace hf::synth
