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
    std::string missing;
    for (const auto& [name, m] : {std::pair<const char*, const cv::Mat*>{"R1", &rig.R1},
                                  {"R2", &rig.R2},
                                  {"P1", &rig.P1},
                                  {"P2", &rig.P2},
                                  {"Q", &rig.Q}})
      if (m->empty()) missing += std::string(missing.empty() ? "" : ", ") + name;
    if (!missing.empty())
      throw RuntimeError("calibration '" + file + "': lacks " + missing +
                         ", which rectification and triangulation need");
    return rig;
  } catch (const std::runtime_error& e) {
    throw RuntimeError(e.what());
  }
}

}  // namespace hf::nodes
