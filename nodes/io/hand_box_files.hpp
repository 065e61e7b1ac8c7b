// hand_box_files: a dataset's hand boxes for each frame of an image sequence, one text file per
// frame (the files matching `glob`, sorted by name as video_source sorts its images, so frame i
// gets file i). Each line of a file is one box `x y w h` (whitespace separated; the Padova hand
// benchmark's det/ folder). The image input only ties the boxes to its frame (and clips them to
// it). A frame beyond the last file or a malformed line is an error naming the file.
//
// Inputs: image (Mat)   Outputs: boxes (HandBoxes)
// Parameters: glob
//
//   - id: boxes
//     type: hand_box_files
//     inputs: { image: camera.image }
//     params: { glob: "${HANDFLOW_DATA:-../shared/data}/hands/skin-masks/det/*.txt" }
#pragma once

#include <string>
#include <vector>

#include "core/node.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

struct HandBoxFilesParams {
  std::string glob;
};

// The boxes of one file (`x y w h` per line); throws RuntimeError naming the file and line.
HandBoxes read_hand_boxes(const std::string& path);

class HandBoxFiles final : public Node {
 public:
  using Params = HandBoxFilesParams;
  static NodeSpec spec();
  explicit HandBoxFiles(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  std::vector<std::string> files_;
};

}  // namespace hf::nodes
