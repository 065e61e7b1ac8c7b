// `handflow eval graphs/finger_count.yaml` (classical) or `graphs/finger_count.mediapipe.yaml`
// (same graph name, MediaPipe landmarks): finger counting on the real still images of
// $HANDFLOW_DATA/hands/finger-count and the skin nodes on the Padova masks (hands/skin-masks).
// Without the data folder the evaluation is skipped, and fails under CI=true; every image and
// label file of the folders is used, and a folder giving fewer frames than it holds is an error.
//
// Split (README "Finger counting"): parameters are chosen on the tuning part only and reported on
// the rest. Finger counting: tuning = epsrc, held out = sign_digits and subhi (by data set).
// Skin: tuning = Padova subset a (images 01-10), held out = b and c (11-30).
//
// Metrics:
//   skin_iou.padova (.a .b .c, .tuning, .heldout)  box_skin_mask against the masks, mean IoU per
//                                                   image; skin_iou.padova_eq1: eq. (1)'s box
//   finger_count_accuracy.<set>   labelled hands whose count is exact (a hand not found counts as
//                                 wrong), sets epsrc, sign_digits, subhi, .all, .tuning, .heldout
//   finger_detection_rate.<set>   labelled hands with a counted hand (subhi: inside its box)
//   finger_count_mae.<set>        mean |count - label| over the found hands
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <ostream>
#include <sstream>

#include "core/data.hpp"
#include "core/error.hpp"
#include "core/graph_config.hpp"
#include "core/mat.hpp"
#include "nodes/eval/evaluator.hpp"
#include "nodes/eval/finger_count_metrics.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::eval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPadovaGraph = "finger_count.skin_padova.yaml";
constexpr int kPadovaImages = 30;

// The regular files of `dir` whose name matches video_source's glob `*` or `*.<ext>`, sorted as
// video_source sorts them (by path).
std::vector<fs::path> sorted_files(const fs::path& dir, const std::string& ext = "") {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && (ext.empty() || e.path().extension() == ext))
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const FingerCounts* counts_of(const std::map<std::string, Packet>& frame) {
  const auto it = frame.find("count.counts");
  return it == frame.end() ? nullptr : it->second.get_if<FingerCounts>();
}

// Runs the graph on the images `glob` (which match `files`) and returns each frame's counts.
std::vector<const FingerCounts*> run_counts(const EvalOptions& opts, const std::string& glob,
                                            size_t files, Collected& keep) {
  keep = run_collect(opts, {"camera.uri=" + glob}, {"count.counts"});
  if (keep.size() != files)
    throw RuntimeError("finger_count eval: the graph gave " + std::to_string(keep.size()) +
                       " frames for the " + std::to_string(files) + " images of " + glob);
  std::vector<const FingerCounts*> out;
  for (const auto& f : keep) out.push_back(counts_of(f));
  return out;
}

// A folder per count (epsrc 1..5, sign-digits 0..5): each image is one labelled hand, scored by
// the largest counted hand of the image.
CountScore score_folders(const EvalOptions& opts, const fs::path& root, std::ostream* log) {
  CountScore s;
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) throw RuntimeError("finger_count eval: no count folders in " + root.string());
  for (const fs::path& dir : dirs) {
    const int label = std::stoi(dir.filename().string());
    const auto files = sorted_files(dir);
    if (files.empty()) throw RuntimeError("finger_count eval: no images in " + dir.string());
    Collected keep;
    const auto counts = run_counts(opts, (dir / "*").string(), files.size(), keep);
    CountScore d;
    for (const FingerCounts* c : counts) d.add(label, largest_hand(c));
    if (log)
      *log << "finger_count: " << root.filename().string() << "/" << dir.filename().string() << ": "
           << d.exact << " of " << d.labelled << " exact, " << d.found << " found\n";
    s.merge(d);
  }
  return s;
}

// subhi: labels.csv rows `filename,width,height,class,xmin,ymin,xmax,ymax`, class `k-hand`.
CountScore score_subhi(const EvalOptions& opts, const fs::path& root, std::ostream* log) {
  const auto labels = read_box_labels(root / "labels.csv");
  const auto files = sorted_files(root, ".jpg");
  if (files.empty()) throw RuntimeError("finger_count eval: no images in " + root.string());
  for (const auto& [name, _] : labels)
    if (!fs::exists(root / name))
      throw RuntimeError("finger_count eval: labels.csv names a missing image '" + name + "'");
  Collected keep;
  const auto counts = run_counts(opts, (root / "*.jpg").string(), files.size(), keep);
  CountScore s;
  for (size_t i = 0; i < files.size(); ++i) {
    const auto it = labels.find(files[i].filename().string());
    if (it == labels.end()) continue;  // an image without a labelled hand
    for (const LabelledBox& b : it->second) s.add(b.count, hand_in_box(counts[i], b.box));
  }
  if (log)
    *log << "finger_count: subhi: " << s.exact << " of " << s.labelled << " boxes exact, "
         << s.found << " found\n";
  return s;
}

void add_count_metrics(Metrics& m, const std::string& set, const CountScore& s,
                       const std::string& target, const std::string& part) {
  const std::string note = std::to_string(s.exact) + " of " + std::to_string(s.labelled) +
                           " exact" + (part.empty() ? "" : "; " + part);
  m["finger_count_accuracy." + set] = {s.accuracy(), target, note};
  m["finger_detection_rate." + set] = {
      s.detection_rate(), "",
      std::to_string(s.found) + " of " + std::to_string(s.labelled) + " hands found"};
  m["finger_count_mae." + set] = {s.mae(), "", "mean |count - label| over the found hands"};
}

void evaluate_padova(const EvalOptions& opts, const fs::path& root, Metrics& m, std::ostream* log) {
  const auto images = sorted_files(root / "rgb", ".jpg");
  const auto masks = sorted_files(root / "mask", ".png");
  const auto dets = sorted_files(root / "det", ".txt");
  if (static_cast<int>(images.size()) != kPadovaImages || masks.size() != images.size() ||
      dets.size() != images.size())
    throw RuntimeError("finger_count eval: " + root.string() + " must hold " +
                       std::to_string(kPadovaImages) + " images, masks and box files, has " +
                       std::to_string(images.size()) + "/" + std::to_string(masks.size()) + "/" +
                       std::to_string(dets.size()));
  EvalOptions skin = opts;
  skin.graph.graph = (fs::path(opts.graph.graph).parent_path() / kPadovaGraph).string();
  skin.graph.sets.clear();  // the user's --set values name the counting graph's nodes
  skin.graph.swaps.clear();
  const Collected c = run_collect(skin, {}, {"skin.mask", "eq1.mask"});
  if (c.size() != images.size())
    throw RuntimeError("finger_count eval: the Padova graph gave " + std::to_string(c.size()) +
                       " frames for " + std::to_string(images.size()) + " images");
  std::vector<double> iou, iou_eq1;
  for (size_t i = 0; i < images.size(); ++i) {
    if (images[i].stem() != masks[i].stem())
      throw RuntimeError("finger_count eval: image " + images[i].string() + " has no mask");
    const cv::Mat truth = cv::imread(masks[i].string(), cv::IMREAD_GRAYSCALE);
    const auto mask_of = [&](const char* port) {
      const auto it = c[i].find(port);
      if (it == c[i].end() || !it->second.holds<cv::Mat>())
        throw RuntimeError(std::string("finger_count eval: no ") + port + " for " +
                           images[i].string());
      return it->second.get<cv::Mat>();
    };
    iou.push_back(mask_iou(mask_of("skin.mask"), truth));
    iou_eq1.push_back(mask_iou(mask_of("eq1.mask"), truth));
    if (log)
      *log << "skin: " << images[i].filename().string() << ": IoU " << iou.back() << " (eq. (1) "
           << iou_eq1.back() << ")\n";
  }
  const auto mean = [](const std::vector<double>& v, size_t from, size_t to) {
    double s = 0;
    for (size_t i = from; i < to; ++i) s += v[i];
    return s / static_cast<double>(to - from);
  };
  m["skin_iou.padova"] = {mean(iou, 0, 30), ">= 0.7", "box_skin_mask, mean over 30 images"};
  m["skin_iou.padova.a"] = {mean(iou, 0, 10), "", "images 01-10 (tuning)"};
  m["skin_iou.padova.b"] = {mean(iou, 10, 20), "", "images 11-20 (held out)"};
  m["skin_iou.padova.c"] = {mean(iou, 20, 30), "", "images 21-30 (held out)"};
  m["skin_iou.padova.tuning"] = {mean(iou, 0, 10), "", "subset a"};
  m["skin_iou.padova.heldout"] = {mean(iou, 10, 30), ">= 0.7", "subsets b, c"};
  m["skin_iou.padova_eq1"] = {mean(iou_eq1, 0, 30), "", "eq. (1)'s fixed box (baseline)"};
}

Metrics finger_count_evaluate(const EvalOptions& opts) {
  std::ostream* log = opts.log;
  const fs::path hands = data_dir() / "hands";
  const fs::path count_root = hands / "finger-count", padova = hands / "skin-masks";
  for (const fs::path& p :
       {count_root / "epsrc", count_root / "sign-digits", count_root / "subhi", padova})
    if (!fs::is_directory(p)) {
      if (in_ci()) throw RuntimeError("finger_count eval: real data missing in CI: " + p.string());
      if (log) *log << "finger_count: no data at " << p << ", skipped (set HANDFLOW_DATA)\n";
      return {};
    }
  const GraphConfig g = load_graph_file(opts.graph.graph);
  const bool mediapipe = std::any_of(g.nodes.begin(), g.nodes.end(), [](const NodeConfig& n) {
    return n.type == "landmark_finger_count";
  });
  const std::string target = mediapipe ? ">= 0.9" : ">= 0.8";
  Metrics m;
  evaluate_padova(opts, padova, m, log);
  const CountScore epsrc = score_folders(opts, count_root / "epsrc", log);
  const CountScore digits = score_folders(opts, count_root / "sign-digits", log);
  const CountScore subhi = score_subhi(opts, count_root / "subhi", log);
  add_count_metrics(m, "epsrc", epsrc, target, "tuning");
  add_count_metrics(m, "sign_digits", digits, target, "held out");
  add_count_metrics(m, "subhi", subhi, target, "held out; per labelled box");
  CountScore all = epsrc, heldout = digits;
  all.merge(digits), all.merge(subhi), heldout.merge(subhi);
  add_count_metrics(m, "all", all, target, "");
  add_count_metrics(m, "tuning", epsrc, "", "epsrc");
  add_count_metrics(m, "heldout", heldout, target, "sign_digits + subhi");
  return m;
}

}  // namespace

HF_REGISTER_EVALUATOR("finger_count",
                      "finger counting on real still images (epsrc, sign-digits, subhi) and skin "
                      "IoU on the Padova masks",
                      finger_count_evaluate)

}  // namespace hf::eval
