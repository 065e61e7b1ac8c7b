// Texture and object helpers shared by the synthetic worlds (scene.cpp's room, desk_world.cpp's
// desk): palettes, noise, wall and wood textures, planes, materials, small skin-like objects.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "nodes/synth/scene.hpp"

namespace hf::synth::parts {

// BGR colours inside the skin rule (wood, beige, cardboard, ...) and outside it.
extern const std::vector<cv::Vec3f> kSkinLike, kNonSkin;

cv::Vec3f pick(Random& rng, const std::vector<cv::Vec3f>& palette);
cv::Vec3f pick_mixed(Random& rng, double skin_share);
// Smooth noise in [-1, 1] of the given size with features about `cell` texels wide.
cv::Mat value_noise(cv::Size size, double cell, Random& rng);
// Multiplies a texture by (1 + amp * noise) at two scales: blotches and grain.
void add_texture_noise(cv::Mat& tex, Random& rng, double blotch, double grain);
void fill(cv::Mat& tex, cv::Rect r, const cv::Vec3f& c);
cv::Mat wall_texture(cv::Size size, double clutter, Random& rng);
cv::Mat wood_texture(cv::Size size, double clutter, Random& rng);
TexturedPlane plane(const cv::Vec3d& origin, const cv::Vec3d& e1, const cv::Vec3d& e2, double mm,
                    cv::Mat tex);
uint8_t add_material(World& w, const Material& m);
// Small skin-like objects (cardboard, wood, an orange, a figurine) in the box [lo, hi].
void add_static_distractors(World& w, Random& rng, int count, cv::Vec3d lo, cv::Vec3d hi);

}  // namespace hf::synth::parts
