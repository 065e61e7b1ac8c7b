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

#include <string>
#include <vector>

namespace hf::synth {

// Returns an exit code: 0 ok, 1 runtime error (cannot write), 2 bad arguments.
int render_dataset(const std::vector<std::string>& args);

}  // namespace hf::synth
