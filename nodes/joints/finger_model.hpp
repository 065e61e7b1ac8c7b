// The finger model the joint-angle estimators assume (lack_joint_angles: phalanx lengths;
// lack_depth_angles: lengths, radii, base joints and rest splay), given as node parameters so the
// estimators do not read the synthetic renderer's own table: a real hand (or a synthetic one of
// other proportions) is described by its own numbers. The defaults are the synthetic hand's
// (nodes/synth/hand_model.cpp, default_dimensions()), so graphs that set nothing are unchanged.
//
// Lists, finger by finger (thumb, index, middle, ring, little), in millimetres at hand scale 1:
//   phalanx_mm      15: proximal, middle, distal length (the last reaches the tip surface;
//                   the thumb has two phalanges, its third is 0)
//   phalanx_radius_mm 15: the capsule radius of each phalanx (thumb's third 0)
//   base_joint_mm   15: x, y, z of the base (MCP) joint in the hand frame (palm mid-plane, +y
//                   towards the fingers, +x towards the thumb)
//   rest_splay_deg  5: each finger's rest direction in the palm plane, degrees towards +x
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/node.hpp"
#include "nodes/synth/hand_model.hpp"

namespace hf::lack {

struct FingerModelLists {
  std::vector<double> phalanx_mm, phalanx_radius_mm, base_joint_mm, rest_splay_deg;
};

// The lists of a HandDimensions (thumb_cmc is not part of them: no estimator uses it).
FingerModelLists finger_model_lists(const hf::synth::HandDimensions& d);
// The synthetic hand's table as lists: the parameters' defaults.
const FingerModelLists& default_finger_model();

// The HandDimensions of the lists; throws ConfigError naming the list whose length is wrong.
hf::synth::HandDimensions finger_model(const FingerModelLists& l);

// The phalanx lengths of finger f (0 = thumb) from a phalanx_mm list of 15 values.
std::array<double, 3> phalanx_lengths(const std::vector<double>& phalanx_mm, int f);

// The ConfigError message for a list of the wrong length, or "" (name: the parameter).
std::string finger_list_error(const std::string& name, const std::vector<double>& v,
                              size_t expected);
// The same as a spec check's issue (validation reports it at the list's file:line:col).
std::optional<ParamIssue> finger_list_issue(const std::string& name, const std::vector<double>& v,
                                            size_t expected);
// The first list of the four with the wrong length.
std::optional<ParamIssue> finger_lists_issue(const FingerModelLists& l);

}  // namespace hf::lack
