#include "nodes/stereo/calibration_file.hpp"

#include <filesystem>

namespace hf::nodes {

std::string resolve_calibration(const std::string& path, const NodeEnv& env) {
  const std::filesystem::path p(path);
  if (p.is_relative() && !env.out_dir.empty() && std::filesystem::exists(env.out_dir / p))
    return (env.out_dir / p).string();
  return path;
}

synth::StereoRig load_calibration(const std::string& path, const NodeEnv& env) {
  if (path.empty()) throw RuntimeError("no calibration file given");
  const std::string file = resolve_calibration(path, env);
  try {
    synth::StereoRig rig = synth::read_stereo_rig(file);
    if (rig.R1.empty() || rig.R2.empty() || rig.P1.empty() || rig.P2.empty() || rig.Q.empty())
      throw RuntimeError("stereo calibration '" + file + "' lacks R1, R2, P1, P2 or Q");
    return rig;
  } catch (const std::runtime_error& e) {
    throw RuntimeError(e.what());
  }
}

}  // namespace hf::nodes
