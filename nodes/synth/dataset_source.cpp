#include "nodes/synth/dataset_source.hpp"

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/registry.hpp"

namespace hf::synth {

NodeSpec DatasetSource::spec() {
  return SpecBuilder<DatasetSource>("dataset_source", "synth")
      .summary(
          "Replays a folder written by `handflow render-dataset` (PNG frames, 16-bit depth, "
          "masks, one ground-truth JSON line per frame) into a graph.")
      .output<cv::Mat>("color", "rgbd: 8UC3 colour")
      .output<cv::Mat>("depth", "rgbd: 16UC1 depth in mm, 0 = no reading")
      .output<cv::Mat>("left", "stereo: 8UC3 left image")
      .output<cv::Mat>("right", "stereo: 8UC3 right image")
      .output<cv::Mat>("frame", "egocentric: 8UC3 frame")
      .output<cv::Mat>("mask", "8UC1 true hand silhouette")
      .output<GroundTruth>("truth", "the recorded ground truth")
      .path(&Params::dir, "dir", "dataset folder (with meta.json and truth.jsonl)", PathRole::input)
      .param(&Params::frames, "frames", "stop after this many frames (-1 = all)", -1, 1e12)
      .param(&Params::loop, "loop", "start again at the end (until `frames`)")
      .example("- id: replay\n  type: dataset_source\n  params: { dir: out/occlusion_1 }")
      .build();
}

void DatasetSource::open(const NodeEnv&) {
  dir_ = p_.dir;
  std::ifstream meta_in(dir_ / "meta.json");
  if (!meta_in) throw RuntimeError("no dataset in '" + p_.dir + "' (meta.json missing)");
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(meta_in);
    fps_ = meta.value("fps", 30.0);
    folders_ = meta.at("folders").get<std::vector<std::string>>();
  } catch (const std::exception& e) {
    throw RuntimeError("'" + (dir_ / "meta.json").string() + "': " + e.what());
  }
  std::ifstream in(dir_ / meta.value("truth", std::string("truth.jsonl")));
  if (!in) throw RuntimeError("no truth.jsonl in '" + p_.dir + "'");
  truth_.clear();
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    try {
      truth_.push_back(nlohmann::json::parse(line).get<GroundTruth>());
    } catch (const std::exception& e) {
      throw RuntimeError("truth.jsonl:" + std::to_string(line_no) + ": " + e.what());
    }
  }
  if (truth_.empty()) throw RuntimeError("dataset '" + p_.dir + "' has no frames");
}

int64_t DatasetSource::expected_frames() const {
  const int64_t n = static_cast<int64_t>(truth_.size());
  if (p_.frames >= 0) return p_.loop ? p_.frames : std::min(p_.frames, n);
  return p_.loop ? -1 : n;
}

void DatasetSource::process(ProcessContext& ctx) {
  const int64_t n = static_cast<int64_t>(truth_.size());
  if ((p_.frames >= 0 && next_ >= p_.frames) || (!p_.loop && next_ >= n))
    return ctx.end_of_stream();
  const int64_t i = next_ % n;
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(i));
  for (const auto& f : folders_) {
    const std::filesystem::path p = dir_ / f / name;
    const cv::Mat img = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    if (img.empty()) throw RuntimeError("cannot read '" + p.string() + "'");
    ctx.emit(f, img);
  }
  ctx.set_media_time(next_ / fps_);
  ctx.emit("truth", truth_[static_cast<size_t>(i)]);
  ++next_;
}

HF_REGISTER_NODE(DatasetSource)

}  // namespace hf::synth
