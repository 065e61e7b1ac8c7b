// chessboard_corners: the inner corners of a chessboard in a view or a stereo pair, refined to
// sub-pixel accuracy (Ng, Tan, Wong, 000_..., Sec. III-A; OpenCV's findChessboardCorners +
// cornerSubPix, as OpenCV's stereo calibration sample). Runs frames in parallel.
//
// Inputs: left (Mat 8UC3/8UC1), right (optional; mono when unconnected or empty), name (optional)
// Outputs: corners (ChessboardCorners: both views' corners, or why the view is unusable)
// Parameters: cols, rows (inner corners), subpix_window (half size, px)
//
//   - id: corners
//     type: chessboard_corners
//     inputs: { left: boards.left, right: boards.right, name: boards.name }
//     params: { cols: 9, rows: 6 }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

struct ChessboardCornersParams {
  int cols = 9, rows = 6;
  int subpix_window = 11;
};

class ChessboardCornersNode final : public Node {
 public:
  using Params = ChessboardCornersParams;
  static NodeSpec spec();
  explicit ChessboardCornersNode(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
};

}  // namespace hf::nodes
