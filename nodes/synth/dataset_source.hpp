// dataset_source: replays a folder written by `handflow render-dataset` (frames + ground truth)
// into any graph, frame by frame, with the media time of the recording. Which image outputs carry
// data depends on the recorded sensor: rgbd fills color and depth, stereo left and right,
// egocentric frame; mask and truth are always filled. The others stay empty.
//
// Outputs: color, depth (16UC1 mm), left, right, frame (Mat 8UC3), mask (Mat 8UC1),
//   truth (GroundTruth)
// Parameters: dir (the dataset folder), frames (stop after this many; -1 = all), loop,
//   preload (decode the whole sequence into memory in open(), on decode_threads threads, so PNG
//   decoding is off the graph's critical path; refused with an error naming the estimate when it
//   would take more than max_preload_mb), decode_threads (0 = one per core), max_preload_mb.
//   The preload time is printed on stderr ("dataset_source 'ID': preloaded ..."), not hidden in
//   the run's frame times. Preloaded frames are the same pixels as decoding frame by frame; they
//   are shared read-only between repetitions when `loop` is set.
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
  bool preload = false;
  int64_t decode_threads = 2;
  double max_preload_mb = 4096;
};

class DatasetSource final : public Node {
 public:
  using Params = DatasetSourceParams;
  static NodeSpec spec();
  explicit DatasetSource(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override { next_ = 0; }
  void close() override { cache_.clear(); }
  int64_t expected_frames() const override;

 private:
  Params p_;
  std::filesystem::path dir_;
  std::vector<std::string> folders_;
  std::vector<GroundTruth> truth_;
  double fps_ = 30;
  int64_t next_ = 0;
  std::string id_;
  // preload: cache_[frame][folder index]; empty when decoding frame by frame
  std::vector<std::vector<cv::Mat>> cache_;

  cv::Mat read(int64_t frame, size_t folder) const;
  void preload_all();
};

}  // namespace hf::synth
