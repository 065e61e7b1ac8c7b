#include "nodes/depth/depth_png_source.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"
#include "nodes/capture/image_file.hpp"

namespace hf::lack {

NodeSpec DepthPngSource::spec() {
  return SpecBuilder<DepthPngSource>("depth_png_source", "depth")
      .summary("Replays a folder of 16-bit depth PNGs (numeric order) as depth in mm.")
      .output<cv::Mat>("depth", "16UC1 depth in mm, 0 = no reading", {"16UC1"})
      .output<cv::Mat>("color", "8UC3 grey-level view of the depth (near = bright)", {"8UC3"})
      .path(&Params::dir, "dir", "folder of 16-bit PNG depth frames", PathRole::input)
      .param(&Params::depth_unit_mm, "depth_unit_mm", "millimetres per depth count (SR305: 0.125)",
             1e-6, 1000)
      .param(&Params::frames, "frames", "stop after this many frames (-1 = all)", -1, 1e12)
      .param(&Params::fps, "fps", "frame rate (media time)", 0.001, 1e6)
      .param(&Params::max_mm, "max_mm", "depth shown as black in the colour view", 1, 1e6)
      .example(
          "- id: camera\n  type: depth_png_source\n"
          "  params: { dir: ../shared/data/hands/depth-sr305/20210326-230536, "
          "depth_unit_mm: 0.125 }")
      .build();
}

std::vector<std::filesystem::path> depth_png_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".png") out.push_back(e.path());
  const auto num = [](const std::filesystem::path& p) {
    const std::string s = p.stem().string();
    return std::all_of(s.begin(), s.end(), ::isdigit) && !s.empty() ? std::stoll(s) : -1;
  };
  std::sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    return num(a) != num(b) ? num(a) < num(b) : a < b;
  });
  return out;
}

namespace {

int64_t stem_number(const std::filesystem::path& p) {
  const std::string s = p.stem().string();
  return !s.empty() && s.size() < 16 && std::all_of(s.begin(), s.end(), ::isdigit) ? std::stoll(s)
                                                                                   : -1;
}

}  // namespace

double DepthPngSource::media_frame(size_t i) const {
  // Numbered names count from the first one; without numbers on all, frames are consecutive.
  const int64_t first = stem_number(files_.front());
  for (const auto& f : files_)
    if (stem_number(f) < 0) return static_cast<double>(i);
  return static_cast<double>(stem_number(files_[i]) - first);
}

void DepthPngSource::open(const NodeEnv&) {
  if (!std::filesystem::is_directory(p_.dir))
    throw RuntimeError("no such folder: '" + p_.dir + "'");
  files_ = depth_png_files(p_.dir);
  if (files_.empty()) throw RuntimeError("no PNG files in '" + p_.dir + "'");
  if (p_.frames >= 0 && static_cast<size_t>(p_.frames) < files_.size()) files_.resize(p_.frames);
}

void DepthPngSource::process(ProcessContext& ctx) {
  // A frame that is corrupt, not 16-bit or of another size than the first is left out, reported
  // as a corrupt input (--strict: an error).
  cv::Mat raw;
  for (; raw.empty(); ++next_) {
    if (next_ >= files_.size()) return ctx.end_of_stream();
    std::string problem;
    raw = nodes::read_image_file(files_[next_].string(), cv::IMREAD_UNCHANGED, problem);
    if (problem.empty() && raw.type() != CV_16UC1)
      problem = "not a 16-bit depth PNG (" + describe_mat(raw) + ")";
    if (problem.empty() && !size_.empty() && raw.size() != size_)
      problem = "is " + describe_mat(raw) + ", the first frame " + std::to_string(size_.width) +
                "x" + std::to_string(size_.height);
    if (!problem.empty()) {
      raw.release();
      ctx.corrupt_input("depth frame '" + files_[next_].string() + "': " + problem);
      continue;
    }
    if (size_.empty()) size_ = raw.size();
    break;
  }
  cv::Mat mm;
  raw.convertTo(mm, CV_16UC1, p_.depth_unit_mm);
  cv::Mat grey;
  mm.convertTo(grey, CV_8UC1, -255.0 / p_.max_mm, 255);
  grey.setTo(0, mm == 0);
  cv::Mat color;
  cv::cvtColor(grey, color, cv::COLOR_GRAY2BGR);
  ctx.set_media_time(media_frame(next_) / p_.fps);
  ctx.emit("depth", std::move(mm));
  ctx.emit("color", std::move(color));
  ++next_;
}

HF_REGISTER_NODE(DepthPngSource)

}  // namespace hf::lack
