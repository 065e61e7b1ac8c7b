#include "nodes/synth/render_dataset.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "nodes/synth/desk_world.hpp"
#include "nodes/synth/fakenect_dump.hpp"
#include "nodes/synth/sensors.hpp"

namespace hf::synth {

namespace {

std::string frame_name(int64_t n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06lld.png", static_cast<long long>(n));
  return buf;
}

void write_png(const std::filesystem::path& dir, const std::string& sub, int64_t n,
               const cv::Mat& img) {
  const std::filesystem::path p = dir / sub / frame_name(n);
  if (!cv::imwrite(p.string(), img)) throw std::runtime_error("cannot write " + p.string());
}

bool valid_sequence(SensorKind k, const std::string& s) {
  for (const auto& n : sequence_names(k))
    if (n == s) return true;
  return false;
}

}  // namespace

int write_dataset(const RenderDatasetOptions& o) {
  const auto& [sensor, sequence, dir_name, frames, seed, repeat, clutter, display, format] = o;
  const std::filesystem::path dir = dir_name;
  const SensorKind kind = sensor == "rgbd"     ? SensorKind::rgbd
                          : sensor == "stereo" ? SensorKind::stereo
                                               : SensorKind::egocentric;
  const auto& styles = display_styles();
  const char* bad = sensor != "rgbd" && sensor != "stereo" && sensor != "egocentric"
                        ? "SENSOR is rgbd, stereo or egocentric"
                    : format != "png" && format != "fakenect" ? "--format is png or fakenect"
                    : std::find(styles.begin(), styles.end(), display) == styles.end()
                        ? "--display is not a display style"
                    : frames < 0                      ? "--frames is negative"
                    : repeat < 1                      ? "--repeat is below 1"
                    : !(clutter >= 0 && clutter <= 1) ? "--clutter is outside [0, 1]"
                                                      : nullptr;
  if (bad) {
    std::cerr << "render-dataset: " << bad << " (handflow render-dataset --help)\n";
    return 2;
  }
  if (format == "fakenect" && kind != SensorKind::rgbd) {
    std::cerr << "render-dataset: --format fakenect records an RGB-D sensor (rgbd), not '" << sensor
              << "'\n";
    return 2;
  }
  if (!valid_sequence(kind, sequence)) {
    std::cerr << "render-dataset: sensor '" << sensor << "' has no sequence '" << sequence
              << "'; one of:";
    for (const auto& n : sequence_names(kind)) std::cerr << " " << n;
    std::cerr << "\n";
    return 2;
  }
  try {
    std::unique_ptr<RgbdSensor> rgbd;
    std::unique_ptr<StereoSensor> stereo;
    std::unique_ptr<EgocentricSensor> ego;
    std::vector<std::string> folders;
    double fps = 30;
    if (kind == SensorKind::rgbd) {
      RgbdConfig c;
      c.sequence = sequence, c.seed = seed, c.repeat = repeat, c.frames = frames,
      c.clutter = clutter;
      rgbd = std::make_unique<RgbdSensor>(c);
      folders = {"color", "depth", "mask"};
      fps = c.fps;
    } else if (kind == SensorKind::stereo) {
      StereoConfig c;
      c.sequence = sequence, c.seed = seed, c.repeat = repeat, c.frames = frames,
      c.clutter = clutter;
      stereo = std::make_unique<StereoSensor>(c);
      folders = {"left", "right", "mask"};
      fps = c.fps;
    } else {
      EgocentricConfig c;
      c.sequence = sequence, c.seed = seed, c.repeat = repeat, c.frames = frames,
      c.clutter = clutter, c.display = display;
      ego = std::make_unique<EgocentricSensor>(c);
      folders = {"frame", "mask"};
      fps = c.fps;
    }
    const int64_t n = rgbd ? rgbd->frames() : stereo ? stereo->frames() : ego->frames();
    if (format == "fakenect") {
      FakenectDump dump(dir, fps);
      std::ofstream truth(dir / "truth.jsonl");
      if (!truth) throw std::runtime_error("cannot write " + (dir / "truth.jsonl").string());
      for (int64_t i = 0; i < n; ++i) {
        const SensorFrame f = rgbd->render(i);
        dump.write(i, f.color, f.depth);
        truth << nlohmann::json(f.truth).dump() << "\n";
      }
      std::cout << "wrote " << n << " frames of " << sensor << "/" << sequence
                << " as a fakenect recording to " << dir.string() << "\n";
      return 0;
    }
    for (const auto& f : folders) std::filesystem::create_directories(dir / f);
    if (stereo) write_stereo_rig(stereo->rig(), (dir / "calibration.yml").string());
    nlohmann::json meta = {{"sensor", sensor},   {"sequence", sequence}, {"fps", fps},
                           {"frames", n},        {"seed", seed},         {"repeat", repeat},
                           {"clutter", clutter}, {"folders", folders},   {"truth", "truth.jsonl"}};
    std::ofstream(dir / "meta.json") << meta.dump(2) << "\n";
    std::ofstream truth(dir / "truth.jsonl");
    if (!truth) throw std::runtime_error("cannot write " + (dir / "truth.jsonl").string());
    for (int64_t i = 0; i < n; ++i) {
      const SensorFrame f = rgbd ? rgbd->render(i) : stereo ? stereo->render(i) : ego->render(i);
      write_png(dir, folders[0], i, f.color);
      if (rgbd) write_png(dir, "depth", i, f.depth);
      if (stereo) write_png(dir, "right", i, f.right);
      write_png(dir, "mask", i, f.mask);
      truth << nlohmann::json(f.truth).dump() << "\n";
    }
    std::cout << "wrote " << n << " frames of " << sensor << "/" << sequence << " to "
              << dir.string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "render-dataset: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace hf::synth
