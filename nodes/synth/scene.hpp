// The synthetic world around the hand: textured planes and objects (a room seen by a Kinect or a
// stereo rig; the desk seen from the head is in desk_world.hpp), lighting with an illumination
// gradient, skin and material shading, and the sensor effects applied to every frame (colour noise,
// motion blur, the Kinect-like depth model, lens distortion).
//
// Colour realism targets the documented skin rule (77 <= Cb <= 127, 133 <= Cr <= 173): skin falls
// mostly inside it but shading, highlights and redness push some pixels out; the background mixes
// large skin-like regions (warm walls, wood, cardboard) with small skin-coloured distractors, in
// proportion to `clutter` (0 = plain and easy, 0.5 = default, 1 = hard).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "nodes/synth/raster.hpp"
#include "nodes/synth/sequences.hpp"

namespace hf::synth {

struct Material {
  cv::Vec3f bgr{128, 128, 128};
  float specular = 0.05f;
  float texture = 0.06f;  // amplitude of the fine surface noise
  bool skin = false;      // shaded like the hand (distractors that are skin)
};

// A rectangle textured with an image: texel (c, r) sits at origin + (c*e1 + r*e2) * mm_per_texel.
struct TexturedPlane {
  cv::Vec3d origin, e1{1, 0, 0}, e2{0, 1, 0};
  double mm_per_texel = 2;
  cv::Mat texture;  // 8UC3
  uint8_t label = kLabelScene;
  bool emissive = false;  // a screen: not lit, only seen
  cv::Mat alpha;  // 8UC1 of the texture's size, 0 = transparent (rounded corners); empty = opaque
};

struct Lighting {
  cv::Vec3d to_light{-0.35, -0.6, -0.72};  // unit vector towards the key light (world frame)
  double ambient = 0.42, diffuse = 0.62, specular = 0.35, shininess = 22;
  cv::Vec3f tint{1, 1, 1};  // white-balance error, BGR
  double level = 1.0;       // exposure
  double grad_x = 0, grad_y = 0, vignette = 0.25;
  // Slow exposure drift of an auto-exposure camera: gain 1 + drift_amp * sin(2 pi t / period +
  // phase) per frame (0 = none; the egocentric sensor applies it).
  double drift_amp = 0, drift_period_s = 8, drift_phase = 0;
};

struct World {
  std::vector<TexturedPlane> planes;
  std::vector<Primitive> objects;
  std::vector<Material> materials;  // indexed by Primitive::material
  Lighting light;
};

// The primary display of the egocentric world (world frame): its lit area and the bezel's outer
// edge, in the order top-left, top-right, bottom-right, bottom-left.
struct ScreenGeometry {
  std::array<cv::Vec3d, 4> display, bezel;
  cv::Vec3d normal;              // towards the viewer
  bool visible = true;           // false: no lit display (display: none); `display` is then unlit
  std::string style = "laptop";  // laptop, monitor, tv, none
  // Where the hand points: `display` itself within arm's reach, else the display scaled about the
  // camera to arm's length (monitor, tv), or the empty place of the laptop (none).
  std::array<cv::Vec3d, 4> pointing;
  double pitch_deg = 28;  // the head's downward pitch that centres the display
};

// A camera placed in the world: X_view = R * X_world + t.
struct View {
  Camera cam;
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t{0, 0, 0};
};

World room_world(uint64_t seed, double clutter, bool with_user);

// Skin-coloured objects smaller than the hand moving through the room, at time `t_s`.
std::vector<Primitive> moving_distractors(uint64_t seed, int count, double t_s, uint8_t material,
                                          bool egocentric);

// Brightness gain per pixel (gradient and vignetting), CV_32F.
cv::Mat illumination_gain(const Camera& cam, const Lighting& light);

// The static part of a view, rendered once: z-buffer and lit colour (before noise).
struct Background {
  Buffers buf;
  cv::Mat color;  // 8UC3
};
Background bake_background(const World& world, const View& view, const cv::Mat& gain);

// Skin albedo for a tone between 0 (light) and 1 (dark), BGR.
cv::Vec3f skin_albedo(double tone);

// Shades what was drawn over the background inside `roi`: hand pixels as skin textured in hand
// coordinates (so that the texture moves with the hand and is the same in both stereo views),
// other new pixels with their material.
struct HandShading {
  cv::Vec3f albedo;
  HandPose pose;  // view frame
  double scale = 1;
};
void shade_foreground(const World& world, const View& view, const Background& bg,
                      const Buffers& buf, const cv::Rect& roi, const HandShading& hand,
                      const cv::Mat& gain, cv::Mat& color);

// Blurs the foreground (pixels differing from the background) along `motion` (pixels), blending
// the smeared foreground over the static background, as a camera exposure would.
void motion_blur(const Background& bg, const Buffers& buf, const cv::Rect& roi, cv::Point2d motion,
                 cv::Mat& color);

// Additive sensor noise from a precomputed table, a different window every frame.
class NoiseTable {
 public:
  NoiseTable() = default;
  NoiseTable(cv::Size size, double sigma, uint64_t seed);
  void add_color(cv::Mat& img, uint64_t frame_key) const;
  // Standard-normal samples for a frame (CV_32F window of the image size).
  cv::Mat gaussian(uint64_t frame_key) const;

 private:
  cv::Size size_;
  cv::Mat pos_, neg_, unit_;
};

// Kinect-like depth from the z-buffer: no reading outside [min, max] range, in the IR projector's
// shadow (75 mm to the right of the camera) and on some occluding-edge and grazing pixels;
// noise growing with the square of the distance; disparity quantisation of 1/8 pixel.
struct DepthModel {
  double min_mm = 250, max_mm = 4000;
  double noise = 1.0;  // scales the noise sigma
  double projector_baseline_mm = 75;
  double focal_px = 525;
};
cv::Mat kinect_depth(const Buffers& buf, const DepthModel& model, const NoiseTable& noise,
                     uint64_t frame_key);

// Maps that apply lens distortion: rendered (ideal) canvas -> distorted image of `out` size.
// `ideal` is the canvas camera (with a margin), K/D the real camera.
void distortion_maps(const cv::Matx33d& K, const cv::Mat& D, cv::Size out, const Camera& ideal,
                     cv::Mat& map_x, cv::Mat& map_y);
// Projects camera-frame points through K and D (distorted pixel coordinates).
cv::Point2d project_distorted(const cv::Matx33d& K, const cv::Mat& D, const cv::Point3d& p);

}  // namespace hf::synth
