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
#include <istream>
#include <string>
#include <vector>

#include "core/mat.hpp"
#include "nodes/synth/ground_truth.hpp"

namespace hf::synth {

// What meta.json tells a reader: the frame rate, the image folders (each an output port) and the
// truth file beside it.
struct DatasetIndex {
  double fps = 30;
  std::vector<std::string> folders;
  std::string truth = "truth.jsonl";
};
// Parses meta.json; throws RuntimeError naming `where` and what is wrong (not JSON, no folders,
// an unknown folder, fps <= 0, a truth path that leaves the folder).
DatasetIndex parse_dataset_meta(std::istream& in, const std::string& where);
// One GroundTruth JSON object per non-empty line; throws RuntimeError "where:line: why".
std::vector<GroundTruth> parse_truth(std::istream& in, const std::string& where);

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
  void reset() override {
    next_ = 0;
    skipped_ = 0;
  }
  void close() override { cache_.clear(); }
  int64_t expected_frames() const override;

 private:
  Params p_;
  std::filesystem::path dir_;
  std::vector<std::string> folders_;
  std::vector<GroundTruth> truth_;
  double fps_ = 30;
  int64_t next_ = 0;
  int64_t skipped_ = 0;  // corrupt frames left out so far
  std::string id_;
  // preload: cache_[frame][folder index]; empty when decoding frame by frame
  std::vector<std::vector<cv::Mat>> cache_;

  // One image of a frame; a problem throws, or with `problem` is returned there (Mat empty).
  cv::Mat read(int64_t frame, size_t folder, std::string* problem = nullptr) const;
  void preload_all();
};

}  // namespace hf::synth
