// image_writer: writes each image to its own file named from a printf pattern of the frame
// index (PNG, JPEG, ... by extension; 16-bit PNG keeps depth maps exact). Each file is written
// under a temporary name and renamed, so no half-written image is ever visible.
//
// Inputs: image (Mat)
// Parameters: path (pattern, e.g. frames/%06d.png), every (write one frame in N)
//
//   - id: frames
//     type: image_writer
//     inputs: { image: render.overlay }
//     params: { path: "overlay/%06d.png", every: 10 }
#pragma once

#include <filesystem>
#include <string>

#include "core/mat.hpp"

namespace hf::nodes {

struct ImageWriterParams {
  std::string path = "frames/%06d.png";
  int64_t every = 1;
};

class ImageWriter final : public Node {
 public:
  using Params = ImageWriterParams;
  static NodeSpec spec();
  explicit ImageWriter(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  NodeEnv env_;
};

// The file name of `frame` for a printf-style pattern with one integer conversion.
std::string frame_file_name(const std::string& pattern, int64_t frame);

}  // namespace hf::nodes
