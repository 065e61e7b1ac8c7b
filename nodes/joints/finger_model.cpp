#include "nodes/joints/finger_model.hpp"

#include <tuple>

#include "core/error.hpp"

namespace hf::lack {

FingerModelLists finger_model_lists(const hf::synth::HandDimensions& d) {
  FingerModelLists l;
  for (int f = 0; f < hf::synth::kFingers; ++f) {
    for (int k = 0; k < 3; ++k) {
      l.phalanx_mm.push_back(d.length[f][k]);
      l.phalanx_radius_mm.push_back(d.radius[f][k]);
      l.base_joint_mm.push_back(d.base_joint[f][k]);
    }
    l.rest_splay_deg.push_back(d.rest_splay[f]);
  }
  return l;
}

const FingerModelLists& default_finger_model() {
  static const FingerModelLists l = finger_model_lists(hf::synth::default_dimensions());
  return l;
}

std::string finger_list_error(const std::string& name, const std::vector<double>& v,
                              size_t expected) {
  if (v.size() == expected) return "";
  return name + ": expected " + std::to_string(expected) + " values (" +
         (expected == 5 ? "one" : "three") +
         " per finger: thumb, index, middle, ring, little), got " + std::to_string(v.size());
}

std::optional<ParamIssue> finger_list_issue(const std::string& name, const std::vector<double>& v,
                                            size_t expected) {
  const std::string e = finger_list_error(name, v, expected);
  if (e.empty()) return std::nullopt;
  return ParamIssue{name, e.substr(name.size() + 2)};
}

std::optional<ParamIssue> finger_lists_issue(const FingerModelLists& l) {
  constexpr size_t kThree = 3 * hf::synth::kFingers;
  for (const auto& [name, v, n] : {std::tuple<const char*, const std::vector<double>&, size_t>{
                                       "phalanx_mm", l.phalanx_mm, kThree},
                                   {"phalanx_radius_mm", l.phalanx_radius_mm, kThree},
                                   {"base_joint_mm", l.base_joint_mm, kThree},
                                   {"rest_splay_deg", l.rest_splay_deg, hf::synth::kFingers}})
    if (auto issue = finger_list_issue(name, v, n)) return issue;
  return std::nullopt;
}

hf::synth::HandDimensions finger_model(const FingerModelLists& l) {
  if (const auto issue = finger_lists_issue(l)) throw ConfigError(issue->param + ": " + issue->why);
  hf::synth::HandDimensions d = hf::synth::default_dimensions();
  for (int f = 0; f < hf::synth::kFingers; ++f) {
    for (int k = 0; k < 3; ++k) {
      d.length[f][k] = l.phalanx_mm[3 * f + k];
      d.radius[f][k] = l.phalanx_radius_mm[3 * f + k];
      d.base_joint[f][k] = l.base_joint_mm[3 * f + k];
    }
    d.rest_splay[f] = l.rest_splay_deg[f];
  }
  return d;
}

std::array<double, 3> phalanx_lengths(const std::vector<double>& phalanx_mm, int f) {
  if (phalanx_mm.size() != 3 * hf::synth::kFingers)
    throw ConfigError(finger_list_error("phalanx_mm", phalanx_mm, 3 * hf::synth::kFingers));
  return {phalanx_mm[3 * f], phalanx_mm[3 * f + 1], phalanx_mm[3 * f + 2]};
}

}  // namespace hf::lack
