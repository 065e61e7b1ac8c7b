// `handflow eval graphs/egocentric_swipe_screen_frames.yaml`: the screen region on still real
// frames against hand-labelled corners. The frames are every image of
// $HANDFLOW_SCREEN_FRAMES (a glob; default $HANDFLOW_DATA/esp32-cam/screen-frames/*.jpg), the
// labels $HANDFLOW_SCREEN_LABELS (default tests/data/screen_frames_labels.json beside the
// graph's folder): {"frames": {"<file name>": {"corners": [[x, y] x4 TL TR BR BL],
// "uncertain": [bool x4]}}}. Every frame must have a label. A frame with no quad counts its
// corners as missed (not within 5 px); a quad with a corner more than 15 px off is a wrong one.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <ostream>

#include "core/data.hpp"
#include "core/error.hpp"
#include "nodes/eval/evaluator.hpp"
#include "nodes/screen/screen_types.hpp"

namespace hf::eval {
namespace {

constexpr double kWrongPx = 15, kWithinPx = 5;

struct Label {
  std::array<cv::Point2d, 4> corners;
  std::array<bool, 4> uncertain{};
};

std::map<std::string, Label> read_labels(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError("screen frames eval: cannot read labels '" + path.string() + "'");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw RuntimeError("screen frames eval: '" + path.string() + "' is not JSON: " + e.what());
  }
  std::map<std::string, Label> out;
  if (!j.contains("frames") || !j["frames"].is_object())
    throw RuntimeError("screen frames eval: '" + path.string() + "' has no \"frames\" object");
  for (const auto& [name, v] : j["frames"].items()) {
    Label l;
    const auto& c = v.value("corners", nlohmann::json());
    if (!c.is_array() || c.size() != 4)
      throw RuntimeError("screen frames eval: '" + path.string() + "': frame '" + name +
                         "' needs 4 corners");
    for (int k = 0; k < 4; ++k) {
      if (!c[k].is_array() || c[k].size() != 2 || !c[k][0].is_number() || !c[k][1].is_number())
        throw RuntimeError("screen frames eval: '" + path.string() + "': frame '" + name +
                           "' corner " + std::to_string(k) + " is not [x, y]");
      l.corners[k] = {c[k][0].get<double>(), c[k][1].get<double>()};
    }
    if (v.contains("uncertain"))
      for (int k = 0; k < 4 && k < static_cast<int>(v["uncertain"].size()); ++k)
        l.uncertain[k] = v["uncertain"][k].get<bool>();
    out[name] = l;
  }
  return out;
}

Metrics screen_frames_evaluate(const EvalOptions& opts) {
  std::ostream* log = opts.log;
  const char* env_frames = std::getenv("HANDFLOW_SCREEN_FRAMES");
  const char* env_labels = std::getenv("HANDFLOW_SCREEN_LABELS");
  const std::string uri = env_frames && *env_frames
                              ? std::string(env_frames)
                              : (data_dir() / "esp32-cam" / "screen-frames" / "*.jpg").string();
  const std::filesystem::path labels_path =
      env_labels && *env_labels ? std::filesystem::path(env_labels)
                                : std::filesystem::path(opts.graph.graph).parent_path() / ".." /
                                      "tests" / "data" / "screen_frames_labels.json";
  const auto labels = read_labels(labels_path);
  std::vector<std::string> files;
  cv::glob(uri, files, false);
  std::sort(files.begin(), files.end());
  if (files.empty()) throw RuntimeError("screen frames eval: no images match '" + uri + "'");
  for (const auto& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    if (!labels.count(name))
      throw RuntimeError("screen frames eval: image '" + name + "' has no label in '" +
                         labels_path.string() + "'");
  }
  if (log) *log << "screen frames: " << files.size() << " images of " << uri << '\n';
  const Collected c = run_collect(opts, {"camera.uri=" + uri}, {"screen.quad"});
  if (c.size() != files.size())
    throw RuntimeError("screen frames eval: the graph gave " + std::to_string(c.size()) +
                       " frames for " + std::to_string(files.size()) + " images");
  std::vector<double> err;
  int found = 0, wrong = 0, within = 0, certain = 0, certain_within = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string name = std::filesystem::path(files[i]).filename().string();
    const Label& l = labels.at(name);
    auto it = c[i].find("screen.quad");
    const ScreenQuad* q = it == c[i].end() ? nullptr : it->second.get_if<ScreenQuad>();
    std::array<double, 4> e{};
    if (q) {
      ++found;
      double worst = 0;
      for (int k = 0; k < 4; ++k) {
        e[k] = cv::norm(cv::Point2d(q->corners[k]) - l.corners[k]);
        worst = std::max(worst, e[k]);
        err.push_back(e[k]);
      }
      wrong += worst > kWrongPx;
    }
    for (int k = 0; k < 4; ++k) {
      const bool ok = q && e[k] <= kWithinPx;
      within += ok;
      if (!l.uncertain[k]) ++certain, certain_within += ok;
    }
    if (log) {
      *log << "screen frames: " << name << ": ";
      if (!q)
        *log << "no screen";
      else
        for (int k = 0; k < 4; ++k)
          *log << (k ? " " : "") << std::round(e[k] * 10) / 10 << (l.uncertain[k] ? "?" : "");
      *log << (q && *std::max_element(e.begin(), e.end()) > kWrongPx ? "  WRONG" : "") << '\n';
    }
  }
  const double n = static_cast<double>(files.size());
  const std::string frames = std::to_string(files.size()) + " frames";
  Metrics m;
  m["screen_frames.detection_rate"] = {found / n, "",
                                       std::to_string(found) + " of " + frames + " with a quad"};
  m["screen_frames.wrong_quad_rate"] = {
      wrong / n, "== 0",
      std::to_string(wrong) + " of " + frames + " with a corner over 15 px off (none is better)"};
  m["screen_frames.corner_error_px.median"] = {
      median(err), "<= 3", std::to_string(err.size()) + " corners of the frames with a quad"};
  m["screen_frames.within_5px"] = {within / (4 * n), ">= 0.9",
                                   std::to_string(within) + " of " +
                                       std::to_string(4 * files.size()) +
                                       " corners (a frame without a quad misses its 4)"};
  m["screen_frames.within_5px.certain"] = {
      certain ? static_cast<double>(certain_within) / certain : std::nan(""), "",
      std::to_string(certain_within) + " of " + std::to_string(certain) +
          " corners the labels do not mark uncertain"};
  return m;
}

}  // namespace

HF_REGISTER_EVALUATOR("egocentric_swipe_screen_frames",
                      "screen region on still real frames (ESP32 laptop screens) against "
                      "hand-labelled corners: detection, wrong quads, corner error",
                      screen_frames_evaluate)
HF_REGISTER_EVALUATOR("egocentric_swipe_screen_frames_seed_chain",
                      "the seed's screen chain on the same real frames and labels",
                      screen_frames_evaluate)

}  // namespace hf::eval
