// to_grey: grey conversion (002_..., Sec. II-A: I_gray = 0.299 R + 0.587 G + 0.114 B, the single
// channel the edge, line and hand steps use). A grey input passes through.
//
// Inputs: image (Mat 8UC3 BGR or 8UC1)   Outputs: image (Mat 8UC1)
//
//   - id: grey
//     type: to_grey
//     inputs: { image: sharpen.image }
#pragma once

#include "core/node.hpp"

namespace hf::nodes {

class ToGrey final : public Node {
 public:
  using Params = NoParams;
  static NodeSpec spec();
  void process(ProcessContext& ctx) override;
};

}  // namespace hf::nodes
