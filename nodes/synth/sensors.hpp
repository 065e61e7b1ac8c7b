// The three synthetic sensors as plain classes (the nodes synthetic_rgbd, synthetic_stereo and
// synthetic_egocentric wrap them; render_dataset and realism_report use them directly). Each
// renders frame n as a pure function of its configuration and n, so equal seeds give
// byte-identical frames. The config structs are the nodes' Params.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/scene.hpp"
#include "nodes/synth/stereo_rig.hpp"

namespace hf::synth {

struct RgbdConfig {
  std::string sequence = "occlusion_1";
  int64_t seed = 1;
  int repeat = 1;
  int64_t frames = 0;
  double fps = 30;
  double clutter = 0.5;
  double hand_scale = 1.0;
  double skin_tone = -1;
  bool forearm = true;
  bool user = true;
  double color_noise = 3;
  double motion_blur = 0;
  std::string depth_noise = "kinect";  // kinect | sr305 (nodes/synth/sr305_depth.hpp)
  double depth_noise_scale = 1;
  double min_range_mm = 250;
  double max_range_mm = 4000;
};

struct StereoConfig {
  std::string sequence = "palm_pose";
  int64_t seed = 1;
  int repeat = 1;
  int64_t frames = 0;
  double fps = 30;
  double clutter = 0.5;
  double hand_scale = 1.0;
  double skin_tone = -1;
  bool forearm = true;
  double color_noise = 3;
  double motion_blur = 0;
  double baseline_mm = 60;
  double distortion = 1.0;
  std::string calibration_out;
};

struct EgocentricConfig {
  std::string sequence = "swipe_left";
  int64_t seed = 1;
  int repeat = 1;
  int64_t frames = 0;
  double fps = 30;
  double clutter = 0.5;
  double hand_scale = 1.0;
  double skin_tone = -1;
  bool forearm = true;
  double color_noise = 4;
  double motion_blur = 0.5;
  double distortion = 1.0;
  double head_motion = 1.0;
  std::string display = "laptop";  // laptop, monitor, tv, random, none (desk_world.hpp)
  std::string wallpaper = "random";
};

struct SensorFrame {
  cv::Mat color, depth, right, mask, mask_right;  // depth: rgbd only; right: stereo only
  GroundTruth truth;
};

// Renders the hand and moving distractors of one frame into one view (shared by the sensors).
class ViewRenderer {
 public:
  ViewRenderer(const World* world, const View& view, double color_noise, uint64_t seed);
  const View& view() const { return view_; }
  const Background& background() const { return bg_; }
  // Draws the hand (view frame) and `extra` into the renderer's z-buffer (restoring from the
  // background only what the previous frame touched) and shades them into `color` (a fresh copy
  // of the background colour); returns the hand's rectangle. buffers() holds the result until the
  // next call.
  cv::Rect render(const std::vector<Capsule>& hand, const std::vector<Primitive>& extra,
                  const HandShading& shading, cv::Mat& color) const;
  const Buffers& buffers() const { return work_; }
  // The same over another background of this view's size (a warped one).
  cv::Rect render(const std::vector<Capsule>& hand, const std::vector<Primitive>& extra,
                  const HandShading& shading, const Background& bg, Buffers& buf,
                  cv::Mat& color) const;
  void finish(cv::Mat& color, uint64_t frame_key) const;  // optics softness + sensor noise
  cv::Mat gain() const { return gain_; }

 private:
  const World* world_;
  View view_;
  Rasterizer ras_;
  cv::Mat gain_;
  Background bg_;
  NoiseTable noise_;
  mutable Buffers work_;
  mutable cv::Rect dirty_;
};

class RgbdSensor {
 public:
  explicit RgbdSensor(const RgbdConfig& cfg);
  ~RgbdSensor();
  int64_t frames() const;
  SensorFrame render(int64_t frame) const;
  const Camera& camera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class StereoSensor {
 public:
  explicit StereoSensor(const StereoConfig& cfg);
  ~StereoSensor();
  int64_t frames() const;
  SensorFrame render(int64_t frame) const;
  const StereoRig& rig() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class EgocentricSensor {
 public:
  explicit EgocentricSensor(const EgocentricConfig& cfg);
  ~EgocentricSensor();
  int64_t frames() const;
  SensorFrame render(int64_t frame) const;
  cv::Matx33d camera_matrix() const;
  cv::Mat distortion() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hf::synth
