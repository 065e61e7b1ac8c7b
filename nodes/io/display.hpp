// display: shows its image input in a HighGUI window (`handflow run --show` adds one per
// render output). Needs a display: without DISPLAY/WAYLAND_DISPLAY it fails at open.
//
// Inputs: image (Mat)   Parameters: title, wait_ms
//
//   - id: show
//     type: display
//     inputs: { image: { from: render.overlay, overflow: drop_oldest, capacity: 1 } }
#pragma once

#include <string>

#include "core/mat.hpp"

namespace hf::nodes {

struct DisplayParams {
  std::string title = "handflow";
  int wait_ms = 1;
};

class Display final : public Node {
 public:
  using Params = DisplayParams;
  static NodeSpec spec();
  explicit Display(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void close() override;

 private:
  Params p_;
  bool opened_ = false;
};

}  // namespace hf::nodes
