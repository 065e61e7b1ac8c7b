#include "nodes/io/hand_box_files.hpp"

#include <algorithm>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec HandBoxFiles::spec() {
  return SpecBuilder<HandBoxFiles>("hand_box_files", "io")
      .summary("A dataset's hand boxes per frame: file i of a sorted glob, one `x y w h` a line.")
      .reference("Padova hand benchmark, det/ folder")
      .input<cv::Mat>("image", "the frame the boxes belong to (clips them)")
      .output<HandBoxes>("boxes", "the frame's boxes")
      .path(&Params::glob, "glob", "the box files (sorted by name: frame i = file i)",
            PathRole::input)
      .example(
          "- id: boxes\n  type: hand_box_files\n  inputs: { image: camera.image }\n"
          "  params: { glob: \"${HANDFLOW_DATA:-../shared/data}/hands/skin-masks/det/*.txt\" }")
      .build();
}

HandBoxes read_hand_boxes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError("hand_box_files: cannot read '" + path + "'");
  HandBoxes out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(line);
    int x = 0, y = 0, w = 0, h = 0;
    std::string rest;
    if (!(s >> x >> y >> w >> h) || (s >> rest) || w <= 0 || h <= 0)
      throw RuntimeError("hand_box_files: '" + path + "' line " + std::to_string(n) +
                         ": expected `x y w h` with w, h > 0, got '" + line + "'");
    out.boxes.emplace_back(x, y, w, h);
  }
  return out;
}

void HandBoxFiles::open(const NodeEnv&) {
  if (p_.glob.empty()) throw RuntimeError("hand_box_files: no 'glob' given");
  std::vector<cv::String> found;
  cv::glob(p_.glob, found, false);
  files_.assign(found.begin(), found.end());
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) throw RuntimeError("hand_box_files: no files match '" + p_.glob + "'");
}

void HandBoxFiles::process(ProcessContext& ctx) {
  const cv::Mat& image = require_mat(ctx, "image");
  const int64_t f = ctx.frame();
  if (f < 0 || static_cast<size_t>(f) >= files_.size())
    throw RuntimeError("hand_box_files: frame " + std::to_string(f) + " but only " +
                       std::to_string(files_.size()) + " files match '" + p_.glob + "'");
  HandBoxes b = read_hand_boxes(files_[static_cast<size_t>(f)]);
  for (cv::Rect& r : b.boxes) r &= cv::Rect({0, 0}, image.size());
  std::erase_if(b.boxes, [](const cv::Rect& r) { return r.empty(); });
  ctx.emit("boxes", std::move(b));
}

HF_REGISTER_NODE(HandBoxFiles)

}  // namespace hf::nodes
