// kinect_source: a Microsoft Kinect v1 (or its fakenect recording) through libfreenect (issue 28).
// A live source: frames come at the device's 30 fps whether or not the graph keeps up, so the
// scheduler puts a drop-oldest ring behind it; a frame's media time is the device timestamp.
// Outputs `color` (8UC3 BGR 640x480) and `depth` (16UC1 mm, 0 = no reading, registered to color).
// Depth: `depth: registered` asks libfreenect for FREENECT_DEPTH_REGISTERED (mm, mapped onto the
// RGB camera by the device's own calibration); `depth: raw` takes FREENECT_DEPTH_11BIT and converts
// with nodes/capture/kinect_raw_depth.hpp (Magnenat's tangent formula), unregistered on a real
// device; `auto` (default) is `raw` under fakenect (its recordings carry no calibration) and
// `registered` on a device. Parameters: device index, tilt (degrees), LED colour, frames.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "core/mat.hpp"
#include "core/node.hpp"

struct _freenect_context;
struct _freenect_device;

namespace hf::kinect {

struct KinectSourceParams {
  int64_t device = 0;
  std::string depth = "auto";
  double tilt_deg = 0;
  std::string led = "green";
  int64_t frames = -1;
  double first_frame_timeout_s = 5;
};

class KinectSource final : public Node {
 public:
  using Params = KinectSourceParams;
  static NodeSpec spec();
  explicit KinectSource(const Params& p) : p_(p) {}
  ~KinectSource() override { close(); }
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  bool live() const override { return true; }
  int64_t expected_frames() const override { return p_.frames; }

  // libfreenect's callbacks (called inside freenect_process_events on the capture thread).
  void on_depth(const void* data, uint32_t timestamp);
  void on_video(const void* data, uint32_t timestamp);

 private:
  struct Pending {
    cv::Mat image;
    uint32_t ts = 0;
    bool ready = false;
  };
  [[noreturn]] void open_failed(const std::string& what) const;
  double media_time(uint32_t ts);

  Params p_;
  std::string id_;
  _freenect_context* ctx_ = nullptr;
  _freenect_device* dev_ = nullptr;
  bool fakenect_ = false, raw_ = false, streaming_ = false;
  Pending depth_, color_;
  int64_t emitted_ = 0, unpaired_ = 0;
  bool have_first_ts_ = false;
  uint32_t last_ts_ = 0;
  uint64_t ticks_ = 0;  // device clock since the first frame, unwrapped
};

}  // namespace hf::kinect
