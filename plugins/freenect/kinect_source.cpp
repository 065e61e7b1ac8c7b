#include "plugins/freenect/kinect_source.hpp"

#include <libfreenect.h>
#include <sys/time.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "nodes/capture/kinect_raw_depth.hpp"
#include "plugins/freenect/fakenect_check.hpp"

namespace hf::kinect {

namespace {

constexpr int kWidth = 640, kHeight = 480;
// The Kinect's frame timestamps count a 60 MHz clock (OpenKinect protocol notes); a 30 fps
// frame period is 2,000,000 ticks, and depth and RGB of one frame carry nearly the same count.
constexpr double kTicksPerSecond = 60e6;
constexpr int32_t kPairToleranceTicks = 1000000;  // half a frame period at 30 fps
constexpr int kEventTimeoutUs = 10000;            // a stop is seen within ~10 ms

// libfreenect reports why an open failed only in its log (the return code is -1 for all):
// collect the messages of the current open.
std::mutex g_log_mu;
std::string g_log;
void collect_log(freenect_context*, freenect_loglevel level, const char* msg) {
  if (level > FREENECT_LOG_WARNING) return;
  std::lock_guard<std::mutex> lock(g_log_mu);
  if (g_log.size() < 4096) g_log += msg;
}
std::string take_log() {
  std::lock_guard<std::mutex> lock(g_log_mu);
  std::string s;
  s.swap(g_log);
  return s;
}

constexpr const char* kPermissionNote =
    "permission denied: the Kinect's USB nodes need a udev rule giving group plugdev access (e.g. "
    "/etc/udev/rules.d/51-kinect.rules with SUBSYSTEM==\"usb\", ATTR{idVendor}==\"045e\", "
    "ATTR{idProduct}==\"02ae\"/\"02ad\"/\"02b0\", MODE=\"0660\", GROUP=\"plugdev\"), your user in "
    "plugdev (sudo usermod -aG plugdev $USER, then log in again) and the device re-plugged";

freenect_led_options led_option(const std::string& s) {
  if (s == "off") return LED_OFF;
  if (s == "red") return LED_RED;
  if (s == "yellow") return LED_YELLOW;
  if (s == "blink_green") return LED_BLINK_GREEN;
  if (s == "blink_red_yellow") return LED_BLINK_RED_YELLOW;
  return LED_GREEN;
}

void depth_cb(freenect_device* dev, void* data, uint32_t ts) {
  static_cast<KinectSource*>(freenect_get_user(dev))->on_depth(data, ts);
}
void video_cb(freenect_device* dev, void* data, uint32_t ts) {
  static_cast<KinectSource*>(freenect_get_user(dev))->on_video(data, ts);
}

}  // namespace

NodeSpec KinectSource::spec() {
  return SpecBuilder<KinectSource>("kinect_source", "capture")
      .summary(
          "A Kinect v1 through libfreenect (or a fakenect recording): BGR 640x480 and depth in "
          "mm registered to it; a live source (drop_oldest), media time = device timestamp.")
      .reference(
          "libfreenect 0.5 (OpenKinect); depth formula: OpenKinect wiki, Imaging Information")
      .output<cv::Mat>("color", "8UC3 BGR 640x480", {"8UC3"})
      .output<cv::Mat>("depth", "16UC1 depth in mm registered to color, 0 = no reading", {"16UC1"})
      .param(&Params::device, "device", "device index (0 = the first Kinect)", 0, 63)
      .choice(&Params::depth, "depth",
              "registered: the device's registered mm; raw: 11-bit converted by the tangent "
              "formula (unregistered on a device); auto: raw under fakenect, else registered",
              {"auto", "registered", "raw"})
      .param(&Params::tilt_deg, "tilt_deg", "tilt motor angle set at open, degrees", -30, 30)
      .choice(&Params::led, "led", "LED while streaming (off at close)",
              {"off", "green", "red", "yellow", "blink_green", "blink_red_yellow"})
      .param(&Params::frames, "frames", "stop after this many frames (-1 = until stopped)", -1,
             1e12)
      .param(&Params::first_frame_timeout_s, "first_frame_timeout_s",
             "error if the device delivers no frame pair within this time", 0.1, 600)
      .example(
          "plugins: [\"${HANDFLOW_BUILD_DIR:-../build}/plugins/freenect.so\"]\nnodes:\n  - id: "
          "camera\n    type: kinect_source\n    params: { device: 0, tilt_deg: 0, led: green }")
      .build();
}

void KinectSource::open_failed(const std::string& what) const {
  const std::string log = take_log();
  std::string why = what;
  if (log.find("ACCESS") != std::string::npos || log.find(": -3") != std::string::npos)
    why += ": " + std::string(kPermissionNote);
  else if (log.find("BUSY") != std::string::npos || log.find(": -6") != std::string::npos ||
           log.find("claim") != std::string::npos)
    why +=
        ": the device is busy (another program, or a kernel driver such as gspca_kinect, has "
        "it; close it or `sudo modprobe -r gspca_kinect`)";
  if (!log.empty()) why += " [libfreenect: " + log.substr(0, log.find_last_not_of('\n') + 1) + "]";
  throw RuntimeError(why);
}

void KinectSource::open(const NodeEnv& env) {
  id_ = env.node_id;
  close();
  fakenect_ = fakenect_loaded();
  if (fakenect_) {
    const char* path = std::getenv("FAKENECT_PATH");
    check_fakenect_dir(path ? path : "");
  }
  // fakenect 0.5.3 plays 11-bit depth only (it aborts on an assertion for any other mode).
  if (fakenect_ && p_.depth == "registered")
    throw RuntimeError(
        "depth: registered is not available under fakenect (its recordings hold raw 11-bit "
        "depth and no registration data): use depth: raw or auto");
  raw_ = p_.depth == "raw" || (p_.depth == "auto" && fakenect_);
  take_log();
  if (freenect_init(&ctx_, nullptr) < 0 || !ctx_) {
    ctx_ = nullptr;
    open_failed(
        "cannot initialise libfreenect (no USB access: libusb found no bus; in a "
        "container /dev/bus/usb must be passed in)");
  }
  freenect_set_log_callback(ctx_, collect_log);
  freenect_set_log_level(ctx_, FREENECT_LOG_WARNING);
  freenect_select_subdevices(
      ctx_, static_cast<freenect_device_flags>(FREENECT_DEVICE_MOTOR | FREENECT_DEVICE_CAMERA));
  const int n = freenect_num_devices(ctx_);
  if (n <= 0)
    open_failed("no Kinect found (device " + std::to_string(p_.device) +
                "; none connected, or not visible: check lsusb for 045e:02ae, and the udev "
                "plugdev rule in plugins/freenect/README.md)");
  if (p_.device >= n)
    open_failed("no Kinect with index " + std::to_string(p_.device) + " (" + std::to_string(n) +
                " connected)");
  if (freenect_open_device(ctx_, &dev_, static_cast<int>(p_.device)) < 0 || !dev_) {
    dev_ = nullptr;
    open_failed("cannot open Kinect " + std::to_string(p_.device));
  }
  freenect_set_user(dev_, this);
  freenect_set_tilt_degs(dev_, p_.tilt_deg);
  freenect_set_led(dev_, led_option(p_.led));
  const freenect_frame_mode video =
      freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB);
  const freenect_frame_mode depth = freenect_find_depth_mode(
      FREENECT_RESOLUTION_MEDIUM, raw_ ? FREENECT_DEPTH_11BIT : FREENECT_DEPTH_REGISTERED);
  if (!video.is_valid || !depth.is_valid || freenect_set_video_mode(dev_, video) < 0 ||
      freenect_set_depth_mode(dev_, depth) < 0)
    open_failed("Kinect " + std::to_string(p_.device) + " refuses 640x480 RGB + " +
                (raw_ ? "11-bit" : "registered") + " depth");
  freenect_set_depth_callback(dev_, depth_cb);
  freenect_set_video_callback(dev_, video_cb);
  if (freenect_start_depth(dev_) < 0 || freenect_start_video(dev_) < 0)
    open_failed("cannot start the streams of Kinect " + std::to_string(p_.device));
  streaming_ = true;
  depth_ = {};
  color_ = {};
  emitted_ = unpaired_ = 0;
  have_first_ts_ = false;
  ticks_ = 0;
}

void KinectSource::on_depth(const void* data, uint32_t ts) {
  const cv::Mat in(kHeight, kWidth, CV_16UC1, const_cast<void*>(data));
  if (raw_) {
    depth_.image.create(kHeight, kWidth, CV_16UC1);
    for (int y = 0; y < kHeight; ++y) {
      const auto* r = in.ptr<uint16_t>(y);
      auto* mm = depth_.image.ptr<uint16_t>(y);
      for (int x = 0; x < kWidth; ++x) mm[x] = raw_to_mm(r[x]);
    }
  } else {
    in.copyTo(depth_.image);
  }
  if (depth_.ready) ++unpaired_;
  depth_.ts = ts;
  depth_.ready = true;
}

void KinectSource::on_video(const void* data, uint32_t ts) {
  const cv::Mat rgb(kHeight, kWidth, CV_8UC3, const_cast<void*>(data));
  cv::cvtColor(rgb, color_.image, cv::COLOR_RGB2BGR);
  if (color_.ready) ++unpaired_;
  color_.ts = ts;
  color_.ready = true;
}

double KinectSource::media_time(uint32_t ts) {
  if (have_first_ts_) ticks_ += static_cast<uint32_t>(ts - last_ts_);  // mod 2^32: wraps
  have_first_ts_ = true;
  last_ts_ = ts;
  return static_cast<double>(ticks_) / kTicksPerSecond;
}

void KinectSource::process(ProcessContext& ctx) {
  if (p_.frames >= 0 && emitted_ >= p_.frames) return ctx.end_of_stream();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::duration<double>(p_.first_frame_timeout_s));
  for (;;) {
    if (depth_.ready && color_.ready) {
      const auto diff = static_cast<int32_t>(depth_.ts - color_.ts);
      if (std::abs(diff) <= kPairToleranceTicks) break;
      // Not one frame: the older one will never get its partner.
      (diff > 0 ? color_ : depth_).ready = false;
      ++unpaired_;
    }
    if (ctx.stopping()) return ctx.end_of_stream();
    if (emitted_ == 0 && std::chrono::steady_clock::now() > deadline)
      throw RuntimeError("Kinect " + std::to_string(p_.device) + " delivered no frame in " +
                         std::to_string(p_.first_frame_timeout_s) + " s");
    timeval timeout{0, kEventTimeoutUs};
    if (freenect_process_events_timeout(ctx_, &timeout) < 0) {
      // fakenect: the recording's end; a device: it is gone (unplugged, USB error).
      if (fakenect_) return ctx.end_of_stream();
      throw RuntimeError("Kinect " + std::to_string(p_.device) +
                         ": USB error while streaming (unplugged?) " + take_log());
    }
  }
  ctx.set_media_time(media_time(depth_.ts));
  depth_.ready = color_.ready = false;
  // Moved out: the next callbacks allocate fresh buffers, so the emitted ones are never rewritten.
  ctx.emit("color", std::move(color_.image));
  ctx.emit("depth", std::move(depth_.image));
  ++emitted_;
}

void KinectSource::close() {
  if (dev_) {
    if (streaming_) {
      freenect_stop_depth(dev_);
      freenect_stop_video(dev_);
      freenect_set_led(dev_, LED_OFF);
    }
    freenect_close_device(dev_);
    dev_ = nullptr;
  }
  streaming_ = false;
  if (ctx_) {
    freenect_shutdown(ctx_);
    ctx_ = nullptr;
  }
  if (unpaired_ > 0)
    std::cerr << id_ << ": " << unpaired_ << " Kinect frames without a partner stream's frame\n";
  unpaired_ = 0;
}

}  // namespace hf::kinect
