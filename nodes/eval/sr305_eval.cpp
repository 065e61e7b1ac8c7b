#include "nodes/eval/sr305_eval.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "core/data.hpp"
#include "core/error.hpp"
#include "nodes/depth/depth_png_source.hpp"
#include "nodes/eval/depth_stats.hpp"
#include "nodes/eval/evaluator.hpp"
#include "nodes/hand/lack_types.hpp"
#include "nodes/synth/hand_model.hpp"

namespace hf::eval {

std::map<std::string, FingertipLabel> read_fingertip_labels(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError("sr305 eval: cannot read labels '" + path.string() + "'");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw RuntimeError("sr305 eval: '" + path.string() + "' is not JSON: " + e.what());
  }
  if (!j.contains("frames") || !j["frames"].is_object())
    throw RuntimeError("sr305 eval: '" + path.string() + "' has no \"frames\" object");
  std::map<std::string, FingertipLabel> out;
  for (const auto& [key, v] : j["frames"].items()) {
    if (!v.is_object())
      throw RuntimeError("sr305 eval: '" + path.string() + "': frame '" + key +
                         "' is not an object of fingers");
    FingertipLabel l;
    for (const auto& [name, p] : v.items()) {
      const auto* it = std::find(synth::kFingerNames.begin(), synth::kFingerNames.end(), name);
      if (it == synth::kFingerNames.end())
        throw RuntimeError("sr305 eval: '" + path.string() + "': frame '" + key +
                           "': unknown finger '" + name + "' (thumb, index, middle, ring, little)");
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        throw RuntimeError("sr305 eval: '" + path.string() + "': frame '" + key + "': " + name +
                           " is not [x, y]");
      l[it - synth::kFingerNames.begin()] = cv::Point2d(p[0].get<double>(), p[1].get<double>());
    }
    out[key] = l;
  }
  return out;
}

int score_frame(const FingertipLabel& label, const FingertipPrediction& pred, NumberingScore& s) {
  int right = 0, labelled = 0;
  for (int k = 0; k < 5; ++k) {
    labelled += label[k].has_value();
    if (!pred[k]) continue;
    int nearest = -1;
    double nd = 1e18;
    for (int j = 0; j < 5; ++j)
      if (label[j] && cv::norm(*pred[k] - *label[j]) < nd)
        nd = cv::norm(*pred[k] - *label[j]), nearest = j;
    if (nearest == k && nd <= kOnFingerPx) {
      ++right;
      s.tip_err.push_back(nd);
    } else {
      ++s.wrong;
    }
  }
  s.labelled += labelled;
  s.named_right += right;
  if (labelled == 5) {
    ++s.five_frames;
    s.five_right += right == 5;
  }
  return right;
}

namespace {

// The depth statistics' synthetic side: a hand held open facing the camera, then occluded.
constexpr const char* kSyntheticGraph = "lack2014_hand_pose.headless.yaml";
constexpr const char* kStatsSequence = "occlusion_1";
constexpr int64_t kStatsFrames = 150;

std::string ratio(int a, int b) {
  return std::to_string(a) + " of " + std::to_string(b);
}

// annotations.txt: "<sequence> <gesture> <left> <right> <subject>"; gesture 1 = the open palm with
// the fingers stretched and apart.
std::map<std::string, int> gesture_of(const std::filesystem::path& root) {
  std::map<std::string, int> out;
  std::ifstream in(root / "annotations.txt");
  std::string dir;
  int gesture = 0, left = 0, right = 0, subject = 0;
  while (in >> dir >> gesture >> left >> right >> subject) out[dir] = gesture;
  return out;
}

// The synthetic sensor's depth measured as the real frames are: the Lack chain on synthetic_rgbd
// (the synthetic graph beside the SR305 one, as written) with `depth_noise` = `preset`.
std::vector<DepthStats> synthetic_stats(const EvalOptions& opts, const std::string& preset) {
  EvalOptions syn = opts;
  syn.graph.graph =
      (std::filesystem::path(opts.graph.graph).parent_path() / kSyntheticGraph).string();
  syn.graph.sets.clear();  // the user's --set values name the SR305 graph's nodes
  syn.graph.swaps.clear();
  const Collected c = run_collect(
      syn, {"camera.sequence=" + std::string(kStatsSequence), "camera.depth_noise=" + preset},
      {"camera.depth", "palm.palm"}, opts.quick ? 40 : kStatsFrames);
  std::vector<DepthStats> out;
  for (const auto& f : c) {
    const auto dp = f.find("camera.depth"), pp = f.find("palm.palm");
    if (dp == f.end() || pp == f.end() || !pp->second.holds<lack::PalmCircle>()) continue;
    if (auto st = measure_hand_depth(dp->second.get<cv::Mat>(), pp->second.get<lack::PalmCircle>()))
      out.push_back(*st);
  }
  return out;
}

void compare_depth(const EvalOptions& opts, const std::vector<DepthStats>& real, Metrics& m) {
  if (real.empty()) return;
  const DepthStats r = median_stats(real);
  const std::vector<DepthStats> pre = synthetic_stats(opts, "sr305");
  const std::vector<DepthStats> kin = synthetic_stats(opts, "kinect");
  if (pre.empty() || kin.empty()) throw RuntimeError("sr305 eval: no synthetic frame to measure");
  const DepthStats p = median_stats(pre), k = median_stats(kin);
  const struct {
    const char* name;
    double DepthStats::*field;
  } stats[] = {{"rim_holes", &DepthStats::rim_holes},
               {"inner_holes", &DepthStats::inner_holes},
               {"palm_noise_mm", &DepthStats::palm_noise_mm},
               {"flying", &DepthStats::flying},
               {"step_mm", &DepthStats::step_mm},
               {"edge_gap", &DepthStats::edge_gap}};
  for (const auto& st : stats) {
    const std::string base = std::string("sr305.depth.") + st.name;
    const double rv = r.*st.field, pv = p.*st.field, kv = k.*st.field;
    m[base + ".real"] = {rv, "", std::to_string(real.size()) + " real frames (median)"};
    m[base + ".synthetic_sr305"] = {
        pv, "", std::to_string(pre.size()) + " synthetic frames; kinect: " + std::to_string(kv)};
    // A real figure of zero gets a floor of 0.001 (a tenth of a per cent), so a synthetic one that
    // is not zero too misses.
    m[base + ".rel_diff"] = {std::abs(pv - rv) / std::max(rv, 1e-3), "<= 0.3",
                             "|synthetic sr305 - real| / real"};
  }
}

Metrics sr305_evaluate(const EvalOptions& opts) {
  std::ostream* log = opts.log;
  const std::filesystem::path root = data_dir() / "hands" / "depth-sr305";
  if (!std::filesystem::is_directory(root)) {
    if (in_ci()) throw RuntimeError("sr305 eval: real data missing in CI: " + root.string());
    if (log) *log << "sr305: no SR305 data at " << root << ", skipped (set HANDFLOW_DATA)\n";
    return {};
  }
  const char* env_labels = std::getenv("HANDFLOW_SR305_LABELS");
  const std::filesystem::path labels_path =
      env_labels && *env_labels ? std::filesystem::path(env_labels)
                                : std::filesystem::path(opts.graph.graph).parent_path() / ".." /
                                      "tests" / "data" / "sr305_fingertip_labels.json";
  const auto labels = read_fingertip_labels(labels_path);
  std::vector<std::filesystem::path> sequences;
  for (const auto& e : std::filesystem::directory_iterator(root))
    if (e.is_directory()) sequences.push_back(e.path());
  std::sort(sequences.begin(), sequences.end());
  if (sequences.empty()) throw RuntimeError("sr305 eval: no sequence folders in " + root.string());
  const std::map<std::string, int> gesture = gesture_of(root);
  std::vector<DepthStats> real_stats;
  Metrics m;
  NumberingScore all;
  for (const auto& dir : sequences) {
    const std::string seq = dir.filename().string();
    const auto files = lack::depth_png_files(dir);
    if (files.empty()) throw RuntimeError("sr305 eval: no PNG frames in " + dir.string());
    for (const auto& f : files)
      if (!labels.count(seq + "/" + f.filename().string()))
        throw RuntimeError("sr305 eval: frame '" + seq + "/" + f.filename().string() +
                           "' has no label in '" + labels_path.string() + "'");
    const Collected c = run_collect(opts, {"camera.dir=" + dir.string()},
                                    {"kalman.fingers", "camera.depth", "palm.palm"});
    if (c.size() != files.size())
      throw RuntimeError("sr305 eval: the graph gave " + std::to_string(c.size()) +
                         " frames for the " + std::to_string(files.size()) + " of " + dir.string());
    NumberingScore s;
    for (size_t i = 0; i < files.size(); ++i) {
      const std::string key = seq + "/" + files[i].filename().string();
      FingertipPrediction pred;
      const auto it = c[i].find("kalman.fingers");
      const lack::NumberedFingers* nf =
          it == c[i].end() ? nullptr : it->second.get_if<lack::NumberedFingers>();
      if (nf)
        for (int k = 0; k < 5; ++k)
          if (nf->finger[k].visible) pred[k] = cv::Point2d(nf->finger[k].tip);
      const auto dp = c[i].find("camera.depth"), pp = c[i].find("palm.palm");
      if (dp != c[i].end() && pp != c[i].end() && dp->second.holds<cv::Mat>() &&
          pp->second.holds<lack::PalmCircle>())
        if (auto st =
                measure_hand_depth(dp->second.get<cv::Mat>(), pp->second.get<lack::PalmCircle>()))
          real_stats.push_back(*st);
      const int wrong_before = s.wrong, labelled_before = s.labelled;
      const int right = score_frame(labels.at(key), pred, s);
      if (log)
        *log << "sr305: " << key << ": " << right << " of " << s.labelled - labelled_before
             << " labelled fingers named right" << (s.wrong > wrong_before ? ", " : "")
             << (s.wrong > wrong_before ? std::to_string(s.wrong - wrong_before) + " wrong" : "")
             << '\n';
    }
    m["sr305.numbered_fingers_rate." + seq] = {
        s.labelled ? static_cast<double>(s.named_right) / s.labelled : std::nan(""), ">= 0.8",
        ratio(s.named_right, s.labelled) + " labelled fingers"};
    // The all-five target (7 of 8 frames) is for the open spread palm (gesture 1).
    const bool open_palm = gesture.count(seq) && gesture.at(seq) == 1;
    if (s.five_frames)
      m["sr305.all_five_rate." + seq] = {
          static_cast<double>(s.five_right) / s.five_frames, open_palm ? ">= 0.875" : "",
          ratio(s.five_right, s.five_frames) + " frames with five labelled fingers" +
              (open_palm ? "; open palm (gesture 1)" : "")};
    all.labelled += s.labelled, all.named_right += s.named_right, all.wrong += s.wrong;
    all.five_frames += s.five_frames, all.five_right += s.five_right;
    all.tip_err.insert(all.tip_err.end(), s.tip_err.begin(), s.tip_err.end());
  }
  m["sr305.numbered_fingers_rate"] = {
      all.labelled ? static_cast<double>(all.named_right) / all.labelled : std::nan(""), ">= 0.8",
      ratio(all.named_right, all.labelled) + " labelled fingers, " +
          std::to_string(sequences.size()) + " sequences"};
  m["sr305.wrong_names"] = {static_cast<double>(all.wrong), "",
                            "reported fingers on another labelled finger or on none"};
  m["sr305.fingertip_error_px.median"] = {
      median(all.tip_err), "<= 6", std::to_string(all.tip_err.size()) + " rightly named fingers"};
  compare_depth(opts, real_stats, m);
  return m;
}

}  // namespace

HF_REGISTER_EVALUATOR("lack2014_hand_pose_sr305",
                      "Lack 2014 on real SR305 depth: fingers numbered right and fingertip error "
                      "against hand-labelled tips (tests/data/sr305_fingertip_labels.json)",
                      sr305_evaluate)

}  // namespace hf::eval
