// Where the runtime nodes of the stereo AR graph find their calibration: a relative path is looked
// up first under the run's output folder (where synthetic_stereo's `calibration_out` writes it in
// the same run, before the consumers open: nodes open sources first) and then as given (e.g.
// out/calibrate_stereo/stereo_calib.yml from the calibration graph).
#pragma once

#include <string>

#include "core/node.hpp"
#include "nodes/synth/stereo_rig.hpp"

namespace hf::nodes {

std::string resolve_calibration(const std::string& path, const NodeEnv& env);
// Reads the rig and checks it has what rectification and eq. (2) need; throws RuntimeError.
synth::StereoRig load_calibration(const std::string& path, const NodeEnv& env);

}  // namespace hf::nodes
