// The scoring of `handflow eval graphs/finger_count*.yaml` (finger_count_eval.cpp), outside the
// evaluator for tests: exact-count accuracy with missed hands as wrong, detection rate, mean
// absolute count error over the found hands; the counted hand belonging to a labelled box; mask
// IoU; subhi's labels.csv.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "nodes/types/hand_types.hpp"

namespace hf::eval {

struct CountScore {
  int labelled = 0, found = 0, exact = 0;
  double abs_error = 0;  // summed over the found hands
  // One labelled hand: `got` is the count reported for it (nullopt: no hand found).
  void add(int label, std::optional<int> got);
  void merge(const CountScore& o);
  double accuracy() const;        // exact / labelled
  double detection_rate() const;  // found / labelled
  double mae() const;             // abs_error / found (NaN when none found)
};

// The count of the largest counted hand (by box area), nullopt when none.
std::optional<int> largest_hand(const FingerCounts* c);

// The count of the hand reported for a labelled box: the counted hand whose box centre lies in
// it (several: the one overlapping it most), nullopt when none.
std::optional<int> hand_in_box(const FingerCounts* c, const cv::Rect& box);

// |a & b| / |a | b| of two masks (non-zero = set); 1 when both are empty.
double mask_iou(const cv::Mat& a, const cv::Mat& b);

struct LabelledBox {
  cv::Rect box;
  int count = 0;
};
// subhi's labels.csv: `filename,width,height,class,xmin,ymin,xmax,ymax` with class `k-hand`, a
// header line first. By file name; throws RuntimeError naming the line on anything else.
std::map<std::string, std::vector<LabelledBox>> read_box_labels(const std::filesystem::path& p);

}  // namespace hf::eval
