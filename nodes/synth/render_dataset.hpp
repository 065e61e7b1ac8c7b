// `handflow render-dataset SENSOR SEQUENCE DIR [--frames N] [--seed S] [--repeat R]
// [--clutter C] [--format png|fakenect]`: renders a synthetic sequence to plain files, so it can be
// inspected and used outside handflow. SENSOR is rgbd, stereo or egocentric. DIR receives
//   meta.json                 sensor, sequence, fps, frames, seed, and the image folders
//   rgbd:       color/NNNNNN.png, depth/NNNNNN.png (16-bit, mm, 0 = no reading)
//   stereo:     left/NNNNNN.png, right/NNNNNN.png, calibration.yml (the rig, OpenCV YAML)
//   egocentric: frame/NNNNNN.png
//   mask/NNNNNN.png           the true hand silhouette (left view for stereo)
//   truth.jsonl               one GroundTruth JSON object per line, in frame order
// dataset_source replays such a folder into a graph. `--format fakenect` (rgbd only) writes a
// libfreenect fakenect recording instead (nodes/synth/fakenect_dump.hpp) plus truth.jsonl, for
// the freenect plugin's kinect_source.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hf::synth {

struct RenderDatasetOptions {
  std::string sensor, sequence, dir;
  int64_t frames = 0;  // 0: the sequence's own length
  int64_t seed = 1;
  int repeat = 1;
  double clutter = 0.5;
  std::string display = "laptop";  // egocentric only: display_styles()
  std::string format = "png";      // or fakenect (rgbd only)
};

// Returns an exit code: 0 ok, 1 runtime error (cannot write), 2 bad arguments.
int write_dataset(const RenderDatasetOptions& o);
// The same from the command's arguments, as `handflow render-dataset ARGS...` parses them
// (nodes/synth/synth_commands.cpp defines them).
int render_dataset(const std::vector<std::string>& args);

}  // namespace hf::synth
