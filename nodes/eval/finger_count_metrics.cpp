#include "nodes/eval/finger_count_metrics.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace hf::eval {

void CountScore::add(int label, std::optional<int> got) {
  ++labelled;
  if (!got) return;
  ++found;
  exact += *got == label;
  abs_error += std::abs(*got - label);
}

void CountScore::merge(const CountScore& o) {
  labelled += o.labelled, found += o.found, exact += o.exact, abs_error += o.abs_error;
}

double CountScore::accuracy() const {
  return labelled ? static_cast<double>(exact) / labelled : std::nan("");
}

double CountScore::detection_rate() const {
  return labelled ? static_cast<double>(found) / labelled : std::nan("");
}

double CountScore::mae() const {
  return found ? abs_error / found : std::nan("");
}

std::optional<int> largest_hand(const FingerCounts* c) {
  if (!c || c->hands.empty()) return std::nullopt;
  const FingerCount* best = &c->hands.front();
  for (const FingerCount& h : c->hands)
    if (h.box.area() > best->box.area()) best = &h;
  return best->count;
}

std::optional<int> hand_in_box(const FingerCounts* c, const cv::Rect& box) {
  if (!c) return std::nullopt;
  const FingerCount* best = nullptr;
  int best_overlap = -1;
  for (const FingerCount& h : c->hands) {
    const cv::Point centre(h.box.x + h.box.width / 2, h.box.y + h.box.height / 2);
    if (!box.contains(centre)) continue;
    const int overlap = (h.box & box).area();
    if (overlap > best_overlap) best_overlap = overlap, best = &h;
  }
  if (!best) return std::nullopt;
  return best->count;
}

double mask_iou(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.size() == b.size() && a.type() == CV_8UC1 && b.type() == CV_8UC1);
  const cv::Mat ma = a != 0, mb = b != 0;
  const int inter = cv::countNonZero(ma & mb), uni = cv::countNonZero(ma | mb);
  return uni ? static_cast<double>(inter) / uni : 1.0;
}

std::map<std::string, std::vector<LabelledBox>> read_box_labels(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw RuntimeError("cannot read labels '" + p.string() + "'");
  std::map<std::string, std::vector<LabelledBox>> out;
  std::string line;
  std::getline(in, line);  // the header
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    const auto bad = [&](const std::string& why) {
      return RuntimeError("'" + p.string() + "' line " + std::to_string(n) + ": " + why + ": '" +
                          line + "'");
    };
    if (f.size() != 8) throw bad("expected 8 fields");
    const size_t dash = f[3].find("-hand");
    if (dash == std::string::npos || dash == 0) throw bad("class is not 'k-hand'");
    LabelledBox b;
    try {
      b.count = std::stoi(f[3].substr(0, dash));
      const int x0 = std::stoi(f[4]), y0 = std::stoi(f[5]), x1 = std::stoi(f[6]),
                y1 = std::stoi(f[7]);
      if (x1 <= x0 || y1 <= y0) throw bad("empty box");
      b.box = cv::Rect(x0, y0, x1 - x0, y1 - y0);
    } catch (const std::logic_error&) {
      throw bad("not a number");
    }
    if (b.count < 0 || b.count > 5) throw bad("count outside 0..5");
    out[f[0]].push_back(b);
  }
  return out;
}

}  // namespace hf::eval
