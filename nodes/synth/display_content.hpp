// What the egocentric world's displays show (desk_world.cpp), drawn in texels of the lit area:
// desktops after the real ESP32 screen frames (a dark forest or a bright wallpaper, a menu bar,
// light and dark-mode windows with title bars and text, some reaching the display's edge, a
// photo window, a dock, date widgets), photos and video frames, switched-off screens, and what
// the glass adds (a glare spot, soft reflections).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "nodes/synth/sequences.hpp"

namespace hf::synth {

// A bright outdoor photo (sky, hills, a red tower) or an indoor one (a room, a bright window).
cv::Mat photo_texture(cv::Size size, Random& rng);
// A desktop; `kind`: dark, bright (a plain bright wallpaper and light windows only) or random
// (dark about two times in three).
cv::Mat desktop_texture(cv::Size size, const std::string& kind, Random& rng);
// What a TV shows: mostly a full-screen photo or video frame (dark when `kind` asks), with a
// player's bar at times; sometimes a desktop.
cv::Mat tv_texture(cv::Size size, const std::string& kind, Random& rng);
// A switched-off screen: near black, with a faint reflection of the room.
cv::Mat off_texture(cv::Size size, Random& rng);
// A round overexposed glare spot with a soft halo (a lamp reflected in the glass), radius in
// texels.
void add_glare(cv::Mat& tex, cv::Point2d centre, double radius);
// Soft reflections on the glass: a low-frequency brightening of up to `amp` grey levels and
// sometimes a slanted band.
void add_reflections(cv::Mat& tex, Random& rng, double amp);

}  // namespace hf::synth
