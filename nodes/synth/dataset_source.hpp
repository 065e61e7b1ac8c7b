// dataset_source: replays a folder written by `handflow render-dataset` (frames + ground truth)
// into any graph, frame by frame, with the media time of the recording. Which image outputs carry
// data depends on the recorded sensor: rgbd fills color and depth, stereo left and right,
// egocentric frame; mask and truth are always filled. The others stay empty.
//
// Outputs: color, depth (16UC1 mm), left, right, frame (Mat 8UC3), mask (Mat 8UC1),
//   truth (GroundTruth)
// Parameters: dir (the dataset folder), frames (stop after this many; -1 = all), loop
//
//   - id: replay
//     type: dataset_source
//     params: { dir: out/occlusion_1 }
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/mat.hpp"
#include "nodes/synth/ground_truth.hpp"

namespace hf::synth {

struct DatasetSourceParams {
  std::string dir;
  int64_t frames = -1;
  bool loop = false;
};

class DatasetSource final : public Node {
 public:
  using Params = DatasetSourceParams;
  static NodeSpec spec();
  explicit DatasetSource(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override { next_ = 0; }
  int64_t expected_frames() const override;

 private:
  Params p_;
  std::filesystem::path dir_;
  std::vector<std::string> folders_;
  std::vector<GroundTruth> truth_;
  double fps_ = 30;
  int64_t next_ = 0;
};

}  // namespace hf::synth
