// chessboard_source: the chessboard views of a calibration (Ng, Tan, Wong, 000_..., Sec. III-A:
// "a set of paired images of a planar chessboard pattern ... in different orientations"), one
// view (mono) or pair (stereo) per frame.
//
// Where the images come from, in order of precedence:
//   list: an OpenCV image list (FileStorage with an `imagelist` sequence, as OpenCV's
//     stereo_calib.xml); stereo: left, right, left, right, ...; mono: one image per entry.
//     Relative names resolve against the list file's folder.
//   left_glob / right_glob: two glob patterns, sorted; right_glob "" = mono.
// Outputs: left (Mat 8UC3), right (Mat 8UC3; empty in mono), name (string, "left|right")
// Parameters: list, left_glob, right_glob, mono
//
//   - id: boards
//     type: chessboard_source
//     params: { list: ../shared/data/opencv-samples/stereo_calib.xml }
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/node.hpp"

namespace hf::nodes {

struct ChessboardSourceParams {
  std::string list;
  std::string left_glob, right_glob;
  bool mono = false;
};

class ChessboardSource final : public Node {
 public:
  using Params = ChessboardSourceParams;
  static NodeSpec spec();
  explicit ChessboardSource(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override { next_ = 0; }
  int64_t expected_frames() const override { return static_cast<int64_t>(views_.size()); }

 private:
  Params p_;
  std::vector<std::pair<std::string, std::string>> views_;  // (left, right); right "" in mono
  size_t next_ = 0;
};

}  // namespace hf::nodes
