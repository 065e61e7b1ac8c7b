// The egocentric world of synthetic_egocentric: a desk (or a room) seen from the head, with one
// primary display and what real desks hold besides, modelled on the ESP32 screen frames
// (data/esp32-cam/screen-frames): a laptop whose lit display shows a dark or a bright wallpaper,
// a menu bar, light and dark-mode windows (some reaching the display edge), a photo window, a
// glare spot and soft reflections, inside a thin black bezel and a rounded aluminium lid with a
// notch, above its keyboard; a second monitor or TV behind showing a bright photo; picture frames
// and a smart display, a window, a keypad, a phone, cables, a book, a mug. Exposure, white balance
// and the exposure drift vary per seed.
#pragma once

#include <string>
#include <vector>

#include "nodes/synth/scene.hpp"

namespace hf::synth {

// The `display` parameter's values: the primary display is a laptop, a desk monitor or a TV
// across the room; `random` picks one of laptop, monitor, tv and none per seed; `none` leaves no
// lit display in view (the laptop closed or absent, the monitors switched off).
const std::vector<std::string>& display_styles();
// The `wallpaper` parameter's values: random, dark, bright.
const std::vector<std::string>& wallpaper_kinds();
// The style `display` stands for with this seed (`random` resolved; the others unchanged).
std::string resolve_display(const std::string& display, uint64_t seed);

struct DeskOptions {
  uint64_t seed = 1;
  double clutter = 0.5;
  std::string display = "laptop";
  std::string wallpaper = "random";
};

World desk_world(const DeskOptions& options, ScreenGeometry* screen);

}  // namespace hf::synth
