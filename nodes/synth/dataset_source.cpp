#include "nodes/synth/dataset_source.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "core/registry.hpp"
#include "nodes/capture/image_file.hpp"

namespace hf::synth {

NodeSpec DatasetSource::spec() {
  return SpecBuilder<DatasetSource>("dataset_source", "synth")
      .summary(
          "Replays a folder written by `handflow render-dataset` (PNG frames, 16-bit depth, "
          "masks, one ground-truth JSON line per frame) into a graph.")
      .output<cv::Mat>("color", "rgbd: 8UC3 colour", {"8UC3"})
      .output<cv::Mat>("depth", "rgbd: 16UC1 depth in mm, 0 = no reading", {"16UC1"})
      .output<cv::Mat>("left", "stereo: 8UC3 left image", {"8UC3"})
      .output<cv::Mat>("right", "stereo: 8UC3 right image", {"8UC3"})
      .output<cv::Mat>("frame", "egocentric: 8UC3 frame", {"8UC3"})
      .output<cv::Mat>("mask", "8UC1 true hand silhouette", {"8UC1"})
      .output<GroundTruth>("truth", "the recorded ground truth")
      .path(&Params::dir, "dir", "dataset folder (with meta.json and truth.jsonl)", PathRole::input)
      .param(&Params::frames, "frames", "stop after this many frames (-1 = all)", -1, 1e12)
      .param(&Params::loop, "loop", "start again at the end (until `frames`)")
      .param(&Params::preload, "preload",
             "decode every frame into memory in open() (in parallel), so decoding is not on the "
             "graph's critical path; the time is printed on stderr")
      .param(&Params::decode_threads, "decode_threads",
             "threads decoding the preload (0 = one per core)", 0, 256)
      .param(&Params::max_preload_mb, "max_preload_mb",
             "preload refuses (error) a sequence whose decoded frames would take more MiB", 1, 1e7)
      .example("- id: replay\n  type: dataset_source\n  params: { dir: out/occlusion_1 }")
      .build();
}

DatasetIndex parse_dataset_meta(std::istream& in, const std::string& where) {
  DatasetIndex index;
  try {
    const nlohmann::json meta = nlohmann::json::parse(in);
    if (!meta.is_object()) throw RuntimeError("not a JSON object");
    index.fps = meta.value("fps", 30.0);
    index.folders = meta.at("folders").get<std::vector<std::string>>();
    index.truth = meta.value("truth", index.truth);
  } catch (const std::exception& e) {
    throw RuntimeError("'" + where + "': " + e.what());
  }
  if (!std::isfinite(index.fps) || index.fps <= 0)
    throw RuntimeError("'" + where + "': fps must be a number > 0, got " +
                       std::to_string(index.fps));
  // Each folder is emitted on the output port of its name; the truth file lies beside meta.json.
  const NodeSpec spec = DatasetSource::spec();
  for (const auto& f : index.folders)
    if (spec.output_index(f) < 0 || f == "truth")
      throw RuntimeError("'" + where + "': unknown image folder '" + f +
                         "' (color, depth, left, right, frame, mask)");
  if (index.truth.empty() || index.truth.find('/') != std::string::npos || index.truth == "." ||
      index.truth == "..")
    throw RuntimeError("'" + where + "': truth must be a file name beside meta.json, got '" +
                       index.truth + "'");
  return index;
}

std::vector<GroundTruth> parse_truth(std::istream& in, const std::string& where) {
  std::vector<GroundTruth> truth;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    try {
      truth.push_back(nlohmann::json::parse(line).get<GroundTruth>());
    } catch (const std::exception& e) {
      throw RuntimeError(where + ":" + std::to_string(line_no) + ": " + e.what());
    }
  }
  return truth;
}

void DatasetSource::open(const NodeEnv& env) {
  id_ = env.node_id;
  cache_.clear();
  dir_ = p_.dir;
  std::ifstream meta_in(dir_ / "meta.json");
  if (!meta_in) throw RuntimeError("no dataset in '" + p_.dir + "' (meta.json missing)");
  const DatasetIndex index = parse_dataset_meta(meta_in, (dir_ / "meta.json").string());
  fps_ = index.fps;
  folders_ = index.folders;
  std::ifstream in(dir_ / index.truth);
  if (!in) throw RuntimeError("no " + index.truth + " in '" + p_.dir + "'");
  truth_ = parse_truth(in, index.truth);
  if (truth_.empty()) throw RuntimeError("dataset '" + p_.dir + "' has no frames");
  if (p_.preload) preload_all();
}

cv::Mat DatasetSource::read(int64_t frame, size_t folder, std::string* problem) const {
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(frame));
  const std::filesystem::path p = dir_ / folders_[folder] / name;
  std::string why;
  cv::Mat img = nodes::read_image_file(p.string(), cv::IMREAD_UNCHANGED, why);
  if (!why.empty()) {
    if (!problem) throw RuntimeError("'" + p.string() + "': " + why);
    *problem = "'" + p.string() + "': " + why;
  }
  return img;
}

void DatasetSource::preload_all() {
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t n = static_cast<int64_t>(truth_.size());
  // only the frames the run can reach (with `loop` every frame is replayed)
  const int64_t count = (p_.frames >= 0 && !p_.loop) ? std::min(p_.frames, n) : n;
  std::vector<std::vector<cv::Mat>> cache(static_cast<size_t>(count),
                                          std::vector<cv::Mat>(folders_.size()));
  if (count == 0) return;
  // estimate from the first frame before decoding the rest
  size_t frame_bytes = 0;
  for (size_t f = 0; f < folders_.size(); ++f) {
    cache[0][f] = read(0, f);
    frame_bytes += cache[0][f].total() * cache[0][f].elemSize();
  }
  const double limit = p_.max_preload_mb * 1024.0 * 1024.0;
  const double estimate = static_cast<double>(frame_bytes) * static_cast<double>(count);
  if (estimate > limit) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "preload of %lld frames would take %.0f MiB, more than max_preload_mb = %.0f "
                  "(raise it, limit `frames`, or set preload: false)",
                  static_cast<long long>(count), estimate / (1024.0 * 1024.0), p_.max_preload_mb);
    throw RuntimeError("dataset_source '" + id_ + "' ('" + p_.dir + "'): " + msg);
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int64_t threads =
      std::min<int64_t>(count, p_.decode_threads > 0 ? p_.decode_threads : cores);
  std::atomic<int64_t> next{1};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mu;
  auto work = [&] {
    for (int64_t i; !failed && (i = next.fetch_add(1)) < count;) {
      try {
        for (size_t f = 0; f < folders_.size(); ++f) cache[static_cast<size_t>(i)][f] = read(i, f);
      } catch (...) {
        std::lock_guard lock(error_mu);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int64_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  size_t bytes = 0;
  for (const auto& frame : cache)
    for (const auto& m : frame) bytes += m.total() * m.elemSize();
  if (static_cast<double>(bytes) > limit)
    throw RuntimeError("dataset_source '" + id_ + "' ('" + p_.dir + "'): preloaded frames take " +
                       std::to_string(bytes >> 20) + " MiB, more than max_preload_mb");
  cache_ = std::move(cache);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  char line[256];
  std::snprintf(line, sizeof line,
                "dataset_source '%s': preloaded %lld frames (%.0f MiB) in %.0f ms on %lld "
                "threads\n",
                id_.c_str(), static_cast<long long>(count), bytes / (1024.0 * 1024.0), ms,
                static_cast<long long>(threads));
  std::cerr << line;
}

int64_t DatasetSource::expected_frames() const {
  const int64_t n = static_cast<int64_t>(truth_.size());
  if (p_.frames >= 0) return p_.loop ? p_.frames : std::min(p_.frames, n);
  return p_.loop ? -1 : n;
}

void DatasetSource::process(ProcessContext& ctx) {
  const int64_t n = static_cast<int64_t>(truth_.size());
  std::vector<cv::Mat> images(folders_.size());
  // A frame with a corrupt image is left out whole (its truth too), reported as a corrupt input
  // (--strict: an error), and the recording's next frame read instead.
  for (int64_t corrupt = 0;; ++corrupt, ++skipped_) {
    if ((p_.frames >= 0 && next_ >= p_.frames) || (!p_.loop && next_ + skipped_ >= n))
      return ctx.end_of_stream();
    if (corrupt == n) throw RuntimeError("every frame of dataset '" + p_.dir + "' is corrupt");
    const int64_t i = (next_ + skipped_) % n;
    if (!cache_.empty()) {
      images = cache_[static_cast<size_t>(i)];  // shared, read-only like every packet's value
      break;
    }
    std::string problem;
    for (size_t f = 0; f < folders_.size() && problem.empty(); ++f)
      images[f] = read(i, f, &problem);
    if (problem.empty()) break;
    ctx.corrupt_input(problem);
  }
  const int64_t i = (next_ + skipped_) % n;
  for (size_t f = 0; f < folders_.size(); ++f) ctx.emit(folders_[f], images[f]);
  ctx.set_media_time(next_ / fps_);
  ctx.emit("truth", truth_[static_cast<size_t>(i)]);
  ++next_;
}

HF_REGISTER_NODE(DatasetSource)

}  // namespace hf::synth
