// `handflow eval graphs/lack2014_hand_pose.sr305.yaml`: the Lack 2014 chain on the real Intel
// SR305 depth frames ($HANDFLOW_DATA/hands/depth-sr305/<sequence>/*.png, every sequence folder and
// every frame in it) against hand-labelled fingertips ($HANDFLOW_SR305_LABELS, default
// tests/data/sr305_fingertip_labels.json beside the graph's folder: {"frames":
// {"<sequence>/<file>":
// {"thumb": [x, y], ...}}}, a finger listed only when it is visible; every frame must have an
// entry). Without the data folder the evaluation is skipped, and fails under CI=true.
//
// A reported finger carries the right name when the labelled tip nearest its tip is the one of its
// name and within kOnFingerPx. Metrics:
//   sr305.numbered_fingers_rate            labelled visible fingers reported with the right name,
//                                           all frames (and .<sequence> per sequence)
//   sr305.all_five_rate.<sequence>          frames with five labelled fingers in which all five
//                                           carry the right name (sequences with such frames;
//                                           target 7 of 8 where annotations.txt says gesture 1,
//                                           the open spread palm)
//   sr305.wrong_names                       reported fingers on another labelled finger or on none
//   sr305.fingertip_error_px.median         rightly named fingers: tip against the label
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace hf::eval {

inline constexpr double kOnFingerPx = 20;

// One frame's labels: the tip of each visible finger (0 thumb .. 4 little), nothing when hidden.
using FingertipLabel = std::array<std::optional<cv::Point2d>, 5>;
// One frame's prediction: the tip of each finger reported with a number.
using FingertipPrediction = std::array<std::optional<cv::Point2d>, 5>;

// Reads {"frames": {"<key>": {"<finger name>": [x, y], ...}}}; throws RuntimeError naming the
// file and the entry on anything else (an unknown finger name, a point that is not [x, y]).
std::map<std::string, FingertipLabel> read_fingertip_labels(const std::filesystem::path& path);

struct NumberingScore {
  int labelled = 0, named_right = 0, wrong = 0;  // fingers
  int five_frames = 0, five_right = 0;           // frames with five labelled fingers
  std::vector<double> tip_err;                   // px, rightly named fingers
};

// Adds one frame to `s`: which labelled fingers the prediction names right, which reported
// fingers are wrong, and the tip errors. Returns the number of rightly named fingers.
int score_frame(const FingertipLabel& label, const FingertipPrediction& pred, NumberingScore& s);

}  // namespace hf::eval
