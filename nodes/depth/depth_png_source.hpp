// depth_png_source: replays 16-bit depth PNGs from a folder as a depth camera, converting the
// sensor's unit to millimetres (e.g. the Intel SR305's 0.125 mm), so the Lack 2014 chain runs on
// real depth recordings (../shared/data/hands/depth-sr305/). Files are read in numeric order of
// their names (30.png before 110.png). Names that are numbers are frame numbers of the recording
// (the SR305 folders keep every 20th frame: 30.png, 50.png, ...): the media time is that number
// / fps, so nodes that count frames see the frames between them (the first file is time 0); other
// names are consecutive frames.
//
// Outputs: depth (Mat 16UC1, mm, 0 = no reading), color (Mat 8UC3, the depth as grey levels,
//   near = bright, for overlays)
// Parameters: dir, depth_unit_mm, frames (-1 = all), fps, max_mm (grey-level scale)
//
//   - id: camera
//     type: depth_png_source
//     params: { dir: ../shared/data/hands/depth-sr305/20210326-230536, depth_unit_mm: 0.125 }
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/mat.hpp"

namespace hf::lack {

struct DepthPngSourceParams {
  std::string dir;
  double depth_unit_mm = 1;
  int64_t frames = -1;
  double fps = 30;
  double max_mm = 1500;
};

class DepthPngSource final : public Node {
 public:
  using Params = DepthPngSourceParams;
  static NodeSpec spec();
  explicit DepthPngSource(const Params& p) : p_(p) {}
  void open(const NodeEnv& env) override;
  void process(ProcessContext& ctx) override;
  void reset() override {
    next_ = 0;
    size_ = {};
  }
  int64_t expected_frames() const override { return static_cast<int64_t>(files_.size()); }

 private:
  double media_frame(size_t i) const;  // frames since the first file (see above)
  Params p_;
  std::vector<std::filesystem::path> files_;
  size_t next_ = 0;
  cv::Size size_;  // the first frame's; a frame of another size is a corrupt input
};

// The PNG files of `dir` in numeric order of their stems.
std::vector<std::filesystem::path> depth_png_files(const std::filesystem::path& dir);

}  // namespace hf::lack
