#include "nodes/eval/egocentric_eval.hpp"
#include "nodes/eval/egocentric_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <ostream>
#include <sstream>

#include "core/data.hpp"
#include "core/error.hpp"
#include "core/graph_config.hpp"
#include "core/mat.hpp"
#include "nodes/eval/evaluator.hpp"
#include "nodes/gesture/gesture_types.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::eval {

std::string real_graph_path(const std::string& graph) {
  std::filesystem::path p(graph);
  return (p.parent_path() / (p.stem().string() + "_real" + p.extension().string())).string();
}

std::string video_graph_path(const std::string& real_graph) {
  std::filesystem::path p(real_graph);
  const auto video = p.parent_path() / (p.stem().string() + "_video" + p.extension().string());
  return std::filesystem::exists(video) ? video.string() : real_graph;
}

bool ti1k_tuning(const std::string& name) {
  const std::string stem = std::filesystem::path(name).stem().string();
  if (stem.rfind("TI1K_IMAGE_", 0) == 0) {
    const std::string digits = stem.substr(11);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return false;
    return std::stoi(digits) <= 60;
  }
  return stem.rfind("translation_", 0) == 0;
}

bool egogestar_tuning(bool is_swipe, const std::string& number, int other_index) {
  return is_swipe ? number == "1" || number == "2" : other_index % 2 == 0;
}

namespace {

template <class T>
const T* get(const std::map<std::string, Packet>& f, const std::string& key) {
  auto it = f.find(key);
  return it == f.end() ? nullptr : it->second.get_if<T>();
}

// The screen chain per display style of the synthetic world (synthetic_egocentric's `display`):
// short hover runs over a few seeds each. A region is wrong when a corner lies more than
// kWrongQuadPx from the truth (corners matched TL, TR, BR, BL); with `none` every frame with a
// region or a refined quad is a false one.
void evaluate_display_styles(const EvalOptions& opts, Metrics& m, std::ostream* log) {
  constexpr double kWrongQuadPx = 15;
  const int seeds = opts.quick ? 2 : 4;
  const std::string frames = std::string("camera.frames=") + (opts.quick ? "40" : "90");
  std::vector<std::string> ports = {"camera.truth", "roi.region"};
  bool has_refined = false;
  for (const auto& n : load_graph_file(opts.graph.graph).nodes) has_refined |= n.id == "refined";
  if (has_refined) ports.push_back("refined.quad");
  for (const std::string style : {"laptop", "monitor", "tv", "none"}) {
    std::vector<double> err;
    int frames_total = 0, visible = 0, regions = 0, wrong = 0, any_quad = 0;
    for (int k = 0; k < seeds; ++k) {
      const Collected c = run_collect(
          opts,
          {"camera.sequence=hover", "camera.display=" + style, "camera.wallpaper=random",
           "camera.seed=" + std::to_string(101 + k), "camera.repeat=1", frames},
          ports);
      for (const auto& f : c) {
        const auto* t = get<synth::GroundTruth>(f, "camera.truth");
        if (!t) continue;
        ++frames_total;
        const auto* r = get<ScreenQuad>(f, "roi.region");
        any_quad += r || get<ScreenQuad>(f, "refined.quad");
        if (!t->screen_visible) continue;
        ++visible;
        if (!r) continue;
        ++regions;
        double worst = 0;
        for (int i = 0; i < 4; ++i) {
          err.push_back(cv::norm(cv::Point2d(r->corners[i]) - t->screen_corners[i]));
          worst = std::max(worst, err.back());
        }
        wrong += worst > kWrongQuadPx;
      }
    }
    const std::string runs = std::to_string(seeds) + " hover runs";
    if (log)
      *log << "egocentric: display " << style << ": " << frames_total << " frames, " << regions
           << " with a region, " << wrong << " wrong, " << any_quad << " with any quad\n";
    if (style == "none") {
      m["screen_false_quad_rate.no_screen"] = {
          frames_total ? static_cast<double>(any_quad) / frames_total : std::nan(""), "== 0",
          std::to_string(any_quad) + " of " + std::to_string(frames_total) +
              " frames without a lit display with a region or quad (" + runs + ")"};
      continue;
    }
    m["screen_corner_error_px." + style] = {upper_median(err), "<= 3",
                                            std::to_string(regions) + " of " +
                                                std::to_string(visible) +
                                                " frames with a region (" + runs + ")"};
    m["screen_detection_rate." + style] = {
        visible ? static_cast<double>(regions) / visible : std::nan(""), "",
        "frames with a region / frames with the screen in view"};
    m["screen_wrong_quad_rate." + style] = {
        visible ? static_cast<double>(wrong) / visible : std::nan(""), "",
        std::to_string(wrong) + " of " + std::to_string(visible) +
            " frames with a corner more than 15 px from the truth"};
  }
}

EvalOptions real_options(const EvalOptions& opts) {
  EvalOptions r = opts;
  r.graph.graph = real_graph_path(opts.graph.graph);
  r.graph.sets.clear();  // the user's --set values name the synthetic graph's nodes
  r.graph.swaps.clear();
  if (!std::filesystem::exists(r.graph.graph))
    throw RuntimeError("egocentric eval: real-data graph '" + r.graph.graph + "' not found");
  return r;
}

// TI1K labels: name -> normalised index tip (labels.txt: name bbox(4) thumb(2) index(2)).
std::map<std::string, cv::Point2d> read_ti1k_labels(const std::filesystem::path& file) {
  std::map<std::string, cv::Point2d> labels;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string name;
    double v[8];
    if (!(ls >> name)) continue;
    for (double& x : v) ls >> x;
    if (ls) labels[name] = {v[6], v[7]};
  }
  return labels;
}

// Index-tip errors of tip_raw.tip on the frames of `c` whose label `key(i)` names; a missed tip
// counts as wrong by the image diagonal, so misses cannot improve a median.
struct TipErrors {
  std::vector<double> err;
  int judged = 0, found = 0;
  void add(double e, bool hit) {
    err.push_back(e);
    ++judged;
    found += hit;
  }
  void add(const TipErrors& o) {
    err.insert(err.end(), o.err.begin(), o.err.end());
    judged += o.judged, found += o.found;
  }
};
// Calls each(i, error, found) for every frame i of `c` whose label `key(i)` names; a missed tip
// counts as wrong by the image diagonal, so misses cannot improve a median.
void tip_errors(const Collected& c, const std::map<std::string, cv::Point2d>& labels,
                const std::function<std::string(size_t)>& key,
                const std::function<void(size_t, double, bool)>& each) {
  for (size_t i = 0; i < c.size(); ++i) {
    auto it = labels.find(key(i));
    const auto* img = get<cv::Mat>(c[i], "camera.image");
    if (it == labels.end() || !img) continue;
    const cv::Point2d truth(it->second.x * img->cols, it->second.y * img->rows);
    const auto* tip = get<Fingertip>(c[i], "tip_raw.tip");
    each(i, tip ? cv::norm(cv::Point2d(tip->point) - truth) : std::hypot(img->cols, img->rows),
         tip != nullptr);
  }
}

// The MediaPipe graphs carry issue 22's stricter targets.
bool learned_graph(const EvalOptions& r) {
  return r.graph.graph.find("mediapipe") != std::string::npos;
}

void evaluate_ti1k(const EvalOptions& opts, Metrics& m, std::ostream* log) {
  const auto dir = data_dir() / "hands" / "ti1k";
  if (!std::filesystem::exists(dir / "labels.txt")) {
    // Reported as metrics without a value (NaN misses every target), not left out: a run
    // without the data must not look like a run that met the targets.
    const std::string missing = "no TI1K data: " + (dir / "labels.txt").string() + " not found";
    if (log) *log << "egocentric: " << missing << '\n';
    for (const char* k : {"ti1k_median", "ti1k_within_20px", "ti1k_clips_median",
                          "ti1k_median_tuning", "ti1k_median_heldout"})
      m[std::string("fingertip_error_px.") + k] = {
          std::nan(""), std::string(k) == "ti1k_median" ? "<= 12" : "", missing};
    return;
  }
  const auto labels = read_ti1k_labels(dir / "labels.txt");
  const std::string uri = (dir / "images" / "*.jpg").string();
  if (log) *log << "egocentric: TI1K, " << labels.size() << " images\n";
  const EvalOptions r = real_options(opts);
  std::vector<std::string> files;
  cv::glob(uri, files, false);
  std::sort(files.begin(), files.end());
  const Collected c = run_collect(r, {"camera.uri=" + uri}, {"camera.image", "tip_raw.tip"});
  // All images, and the two parts of the split (ti1k_tuning) over images and clips.
  TipErrors images, part[2];
  auto name_of = [&](size_t i) {
    return i < files.size() ? std::filesystem::path(files[i]).filename().string() : "";
  };
  tip_errors(c, labels, name_of, [&](size_t i, double e, bool hit) {
    images.add(e, hit);
    part[ti1k_tuning(name_of(i)) ? 0 : 1].add(e, hit);
  });
  const bool learned = learned_graph(r);
  auto note = [](const TipErrors& t, const std::string& what) {
    return std::to_string(t.judged) + " " + what + ", " + std::to_string(t.found) +
           " with a tip; misses = diagonal";
  };
  // The clips: <motion>_1.mp4 with <motion>_1.txt ("Frame_<n>" from 1, the same columns).
  TipErrors clips;
  std::vector<std::filesystem::path> clip_files;
  if (std::filesystem::is_directory(dir / "clips"))
    for (const auto& e : std::filesystem::directory_iterator(dir / "clips"))
      if (e.path().extension() == ".mp4") clip_files.push_back(e.path());
  std::sort(clip_files.begin(), clip_files.end());
  for (const auto& clip : clip_files) {
    const auto clip_labels =
        read_ti1k_labels(std::filesystem::path(clip).replace_extension(".txt"));
    const Collected cc =
        run_collect(r, {"camera.uri=" + clip.string()}, {"camera.image", "tip_raw.tip"});
    TipErrors one;
    tip_errors(
        cc, clip_labels, [](size_t i) { return "Frame_" + std::to_string(i + 1); },
        [&](size_t, double e, bool hit) { one.add(e, hit); });
    const bool tuning = ti1k_tuning(clip.filename().string());
    const std::string what =
        std::string("labelled frames (") + (tuning ? "tuning" : "held out") + ")";
    if (log)
      *log << "egocentric: TI1K clip " << clip.filename().string() << ": " << note(one, what)
           << ", median " << upper_median(one.err) << " px\n";
    m["fingertip_error_px.ti1k_clip." + clip.stem().string()] = {upper_median(one.err), "",
                                                                 note(one, what)};
    clips.add(one);
    part[tuning ? 0 : 1].add(one);
  }
  const auto& err = images.err;
  const double within = err.empty()
                            ? 0.0
                            : static_cast<double>(std::count_if(err.begin(), err.end(),
                                                                [](double e) { return e <= 20; })) /
                                  err.size();
  m["fingertip_error_px.ti1k_median"] = {upper_median(err), learned ? "<= 6" : "<= 12",
                                         note(images, "labelled images")};
  m["fingertip_error_px.ti1k_within_20px"] = {within, "", "fraction of the images"};
  m["fingertip_error_px.ti1k_clips_median"] = {upper_median(clips.err), "",
                                               note(clips, "labelled clip frames")};
  m["fingertip_error_px.ti1k_median_tuning"] = {
      upper_median(part[0].err), "",
      note(part[0], "frames (images 1-60, translation clip): parameters are chosen here")};
  m["fingertip_error_px.ti1k_median_heldout"] = {
      upper_median(part[1].err), learned ? "<= 5" : "<= 12",
      note(part[1], "frames (images 61-120, rotation and scale clips): held out")};
}

EvalOptions video_options(const EvalOptions& opts) {
  EvalOptions r = real_options(opts);
  r.graph.graph = video_graph_path(r.graph.graph);
  return r;
}

void evaluate_egogestar(const EvalOptions& opts, Metrics& m, std::ostream* log) {
  const auto dir = data_dir() / "hands" / "egogestar";
  std::vector<std::filesystem::path> videos;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".mp4") videos.push_back(e.path());
  if (videos.empty()) {
    // As for TI1K: metrics without a value, so the missing data shows as MISSED.
    const std::string missing = "no EgoGestAR data: no .mp4 in " + dir.string();
    if (log) *log << "egocentric: " << missing << '\n';
    m["swipe_accuracy.egogestar"] = {std::nan(""), ">= 0.9", missing};
    m["swipe_false_alarm_rate.egogestar"] = {std::nan(""), "<= 0.15", missing};
    return;
  }
  std::sort(videos.begin(), videos.end());
  const EvalOptions r = video_options(opts);
  if (log) *log << "egocentric: EgoGestAR with " << r.graph.graph << '\n';
  // [0]: all, [1]: tuning split, [2]: held out. Tuning: the swipe videos numbered 1 and 2 and
  // every other non-swipe video in name order (the first, third, ...); the rest is held out.
  int swipes[3] = {}, correct[3] = {}, others[3] = {}, alarms[3] = {};
  int other_index = 0;
  for (const auto& v : videos) {
    const std::string stem = v.stem().string();  // testvideo_<label>_<n>
    const auto a = stem.find('_'), b = stem.rfind('_');
    const std::string label = a == std::string::npos || b <= a ? "" : stem.substr(a + 1, b - a - 1);
    const bool is_swipe = label == "left" || label == "right" || label == "up" || label == "down";
    const std::string number = b == std::string::npos ? "" : stem.substr(b + 1);
    const bool tuning = egogestar_tuning(is_swipe, number, is_swipe ? 0 : other_index++);
    const Collected c = run_collect(r, {"camera.uri=" + v.string()}, {"swipe.event"});
    std::vector<std::string> dirs;
    for (const auto& f : c)
      if (const auto* e = get<SwipeEvent>(f, "swipe.event")) dirs.push_back(e->direction);
    if (log) {
      *log << "egocentric: " << v.filename().string() << (tuning ? " (tuning):" : " (held out):");
      for (const auto& d : dirs) *log << ' ' << d;
      *log << '\n';
    }
    for (int k : {0, tuning ? 1 : 2}) {
      if (is_swipe) {
        ++swipes[k];
        correct[k] += dirs.size() == 1 && dirs[0] == label;
      } else {
        ++others[k];
        alarms[k] += !dirs.empty();
      }
    }
  }
  const char* suffix[3] = {"", "_tuning", "_heldout"};
  const char* what[3] = {"", " (tuning split)", " (held out)"};
  // Issue 22's targets hold on data nobody tuned on: the held-out part carries them too, the
  // MediaPipe graphs' stricter ones.
  const bool learned = learned_graph(r);
  const std::string acc_target = learned ? ">= 0.95" : ">= 0.9";
  const std::string alarm_target = learned ? "<= 0.1" : "<= 0.15";
  for (int k = 0; k < 3; ++k) {
    m[std::string("swipe_accuracy.egogestar") + suffix[k]] = {
        swipes[k] ? static_cast<double>(correct[k]) / swipes[k] : std::nan(""),
        k == 1 ? "" : acc_target,
        std::to_string(correct[k]) + " of " + std::to_string(swipes[k]) + " swipe videos" +
            what[k]};
    m[std::string("swipe_false_alarm_rate.egogestar") + suffix[k]] = {
        others[k] ? static_cast<double>(alarms[k]) / others[k] : std::nan(""),
        k == 1 ? "" : alarm_target,
        std::to_string(alarms[k]) + " of " + std::to_string(others[k]) + " non-swipe videos" +
            what[k]};
  }
}

// Swipes scored and screen/fingertip errors gathered over runs of the graph.
struct SwipeRuns {
  SwipeScore swipes;
  std::vector<double> corner_err, tip_err;
  int region_frames = 0, tip_frames = 0, tip_truth = 0;
  size_t frames = 0;
};

// Runs each sequence with `sets` and adds what it gives to `r`.
void run_swipes(const EvalOptions& opts, std::initializer_list<const char*> sequences,
                const std::vector<std::string>& sets, const std::string& what,
                const std::vector<std::string>& ports, SwipeRuns& r, std::ostream* log) {
  for (const char* seq : sequences) {
    if (log) *log << "egocentric: " << seq << what << '\n';
    std::vector<std::string> all = {std::string("camera.sequence=") + seq};
    all.insert(all.end(), sets.begin(), sets.end());
    const Collected c = run_collect(opts, all, ports);
    score_swipes(c, r.swipes, log);
    add_errors(c, r.corner_err, r.tip_err, r.region_frames, r.tip_frames, r.tip_truth);
    r.frames += c.size();
  }
}

// What a variant of the graph is evaluated on: everything (the documented graph), the synthetic
// world only (a variant without real-data graphs of its own, e.g. the seed's screen chain), or
// the fingertip and swipe metrics only (the screen region taken from the synthetic truth).
enum class Scope { all, synthetic, true_screen };

Metrics evaluate_egocentric(const EvalOptions& opts, Scope scope) {
  Metrics m;
  std::ostream* log = opts.log;
  const std::string reps = "camera.repeat=" + std::string(opts.quick ? "2" : "6");
  const std::vector<std::string> ports = {"camera.truth", "swipe.event", "tip.tip", "roi.region"};
  SwipeRuns runs;
  run_swipes(opts, {"swipe_left", "swipe_right", "swipe_up", "swipe_down"}, {reps}, "", ports, runs,
             log);
  const SwipeScore& sw = runs.swipes;
  m["swipe_accuracy"] = {sw.swipes ? static_cast<double>(sw.correct) / sw.swipes : 0.0, ">= 0.97",
                         std::to_string(sw.correct) + " of " + std::to_string(sw.swipes) +
                             " swipes detected once, right direction"};
  m["swipe_false_alarms.swipes"] = {static_cast<double>(sw.stray_events), "",
                                    "events outside every scripted swipe"};
  for (const char* seq : {"hover", "wander"}) {
    if (log) *log << "egocentric: " << seq << '\n';
    const Collected c = run_collect(opts, {std::string("camera.sequence=") + seq, reps}, ports);
    SwipeScore s;
    score_swipes(c, s, log);
    const int regions0 = runs.region_frames, tips0 = runs.tip_frames;
    add_errors(c, runs.corner_err, runs.tip_err, runs.region_frames, runs.tip_frames,
               runs.tip_truth);
    if (log)
      *log << "egocentric: " << seq << ": " << c.size() << " frames, "
           << runs.region_frames - regions0 << " with a region, " << runs.tip_frames - tips0
           << " with a tip, " << s.stray_events << " events\n";
    runs.frames += c.size();
    const double minutes = std::max(s.minutes, 1e-9);
    m[std::string("swipe_false_alarms.") + seq] = {
        s.stray_events / minutes, "<= 0.5",
        std::to_string(s.stray_events) + " events in " + std::to_string(s.minutes * 60) + " s"};
  }
  m["screen_corner_error_px.median"] = {upper_median(runs.corner_err), "<= 3",
                                        std::to_string(runs.region_frames) + " of " +
                                            std::to_string(runs.frames) + " frames with a region"};
  m["fingertip_error_px.median"] = {upper_median(runs.tip_err), "<= 4",
                                    std::to_string(runs.tip_frames) + " of " +
                                        std::to_string(runs.tip_truth) +
                                        " frames with the true tip inside the screen"};
  m["fingertip_detection_rate"] = {
      runs.tip_truth ? static_cast<double>(runs.tip_frames) / runs.tip_truth : 0.0, "",
      "frames with the true tip inside the screen"};
  {
    // The same swipes on dark display content (the graph's camera may show bright content).
    SwipeRuns dark;
    run_swipes(opts, {"swipe_left", "swipe_up"}, {reps, "camera.wallpaper=dark"},
               " on a dark wallpaper", ports, dark, log);
    const SwipeScore& s = dark.swipes;
    m["swipe_accuracy.dark_wallpaper"] = {
        s.swipes ? static_cast<double>(s.correct) / s.swipes : 0.0, ">= 0.97",
        std::to_string(s.correct) + " of " + std::to_string(s.swipes) +
            " swipes (swipe_left, swipe_up) on dark display content"};
    m["screen_corner_error_px.dark_wallpaper"] = {
        upper_median(dark.corner_err), "<= 3",
        std::to_string(dark.region_frames) + " frames with a region"};
    m["fingertip_error_px.dark_wallpaper"] = {upper_median(dark.tip_err), "<= 4",
                                              std::to_string(dark.tip_frames) + " of " +
                                                  std::to_string(dark.tip_truth) +
                                                  " frames with the true tip inside the screen"};
  }
  if (log && scope == Scope::all && (!opts.graph.sets.empty() || !opts.graph.swaps.empty())) {
    const std::string real = real_graph_path(opts.graph.graph);
    *log << "egocentric: --set/--swap apply to " << opts.graph.graph
         << " only; the real-data graphs (" << real << ", " << video_graph_path(real)
         << ") run as written: edit those files to change them\n";
  }
  if (scope != Scope::true_screen) evaluate_display_styles(opts, m, log);
  if (scope == Scope::all) {
    evaluate_ti1k(opts, m, log);
    if (!opts.quick) evaluate_egogestar(opts, m, log);
  } else if (log) {
    *log << "egocentric: " << opts.graph.graph
         << (scope == Scope::true_screen
                 ? " takes the screen from the synthetic truth: no screen or real-data metrics\n"
                 : " is a variant without real-data graphs: synthetic metrics only\n");
  }
  return m;
}

Metrics egocentric_evaluate(const EvalOptions& opts) {
  return evaluate_egocentric(opts, Scope::all);
}

Metrics egocentric_synthetic_evaluate(const EvalOptions& opts) {
  return evaluate_egocentric(opts, Scope::synthetic);
}

Metrics egocentric_true_screen_evaluate(const EvalOptions& opts) {
  return evaluate_egocentric(opts, Scope::true_screen);
}

}  // namespace

HF_REGISTER_EVALUATOR("egocentric_swipe",
                      "ESP32 first-person system: swipe accuracy and false alarms, screen corner "
                      "and fingertip error, screens per display style and false screens "
                      "(synthetic); TI1K fingertips, EgoGestAR swipes (real)",
                      egocentric_evaluate)
HF_REGISTER_EVALUATOR("egocentric_swipe_seed_chain",
                      "the egocentric swipe chain with the seed's screen chain (synthetic metrics)",
                      egocentric_synthetic_evaluate)
HF_REGISTER_EVALUATOR("egocentric_swipe_true_screen",
                      "the egocentric swipe chain with the true screen region (synthetic): "
                      "fingertip and swipe metrics apart from the screen chain",
                      egocentric_true_screen_evaluate)

}  // namespace hf::eval
