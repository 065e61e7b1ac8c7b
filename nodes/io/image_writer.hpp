// image_writer: writes each image to its own file named from a pattern of the frame index (PNG,
// JPEG, ... by extension; 16-bit PNG keeps depth maps exact). Each file is written under a
// temporary name and renamed, so no half-written image is ever visible.
//
// Inputs: image (Mat)
// Parameters: path (pattern with one %d, %Nd or %0Nd, e.g. frames/%06d.png), every (write one
// frame in N)
//
//   - id: frames
//     type: image_writer
//     inputs: { image: render.overlay }
//     params: { path: "overlay/%06d.png", every: 10 }
#pragma once

#include <atomic>
#include <filesystem>
#include <string>

#include "core/mat.hpp"

namespace hf::nodes {

// A file-name pattern with exactly one frame-index conversion: %d, %Nd (padded with spaces to N
// characters) or %0Nd (with zeros); %% is a literal '%'. Parsed here, never handed to printf: a
// path is user text, and printf reads anything after a '%' in it as an instruction.
struct FramePattern {
  std::string prefix, suffix;  // the text around the conversion, %% already made '%'
  int width = 0;               // N; 0 = as many digits as the number has
  bool zero_pad = false;

  // Parses `pattern`; returns what is wrong with it ("" when it is fine) and leaves `out` as is.
  static std::string parse(const std::string& pattern, FramePattern& out);
  std::string name(int64_t frame) const;
};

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
  void close() override;

 private:
  Params p_;
  FramePattern pattern_;
  NodeEnv env_;
  std::atomic<int64_t> written_{0};
};

}  // namespace hf::nodes
