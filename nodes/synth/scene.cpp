#include "nodes/synth/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "nodes/synth/scene_parts.hpp"

namespace hf::synth {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}  // namespace

namespace parts {

// BGR colours inside the skin rule (wood, beige, cardboard, warm white, tan, peach, brown) and
// outside it (greys, blues, greens, white, black, saturated colours).
const std::vector<cv::Vec3f> kSkinLike = {{70, 120, 170},  {175, 200, 225}, {95, 145, 195},
                                          {200, 215, 230}, {120, 150, 200}, {160, 170, 230},
                                          {40, 70, 110},   {110, 160, 210}, {140, 175, 215}};
const std::vector<cv::Vec3f> kNonSkin = {{128, 128, 128}, {180, 120, 60}, {80, 140, 70},
                                         {235, 235, 235}, {35, 35, 38},   {40, 40, 200},
                                         {90, 50, 30},    {150, 140, 60}, {60, 200, 220},
                                         {200, 190, 180}, {100, 100, 95}, {170, 160, 150}};

cv::Vec3f pick(Random& rng, const std::vector<cv::Vec3f>& palette) {
  return palette[rng.integer(0, static_cast<int>(palette.size()) - 1)];
}

cv::Vec3f pick_mixed(Random& rng, double skin_share) {
  return rng.uniform() < skin_share ? pick(rng, kSkinLike) : pick(rng, kNonSkin);
}

// Smooth noise in [-1, 1] of the given size with features about `cell` texels wide.
cv::Mat value_noise(cv::Size size, double cell, Random& rng) {
  const int gw = std::max(2, static_cast<int>(size.width / cell) + 2);
  const int gh = std::max(2, static_cast<int>(size.height / cell) + 2);
  cv::Mat grid(gh, gw, CV_32F);
  for (int r = 0; r < gh; ++r)
    for (int c = 0; c < gw; ++c) grid.at<float>(r, c) = static_cast<float>(rng.uniform(-1, 1));
  cv::Mat out;
  cv::resize(grid, out, size, 0, 0, cv::INTER_CUBIC);
  return out;
}

// Multiplies a texture by (1 + amp * noise) at two scales: blotches and grain.
void add_texture_noise(cv::Mat& tex, Random& rng, double blotch, double grain) {
  const cv::Mat n1 = value_noise(tex.size(), 40, rng), n2 = value_noise(tex.size(), 3, rng);
  cv::Mat gain = 1.0 + blotch * n1 + grain * n2;
  cv::Mat f;
  tex.convertTo(f, CV_32FC3);
  std::vector<cv::Mat> ch;
  cv::split(f, ch);
  for (auto& c : ch) c = c.mul(gain);
  cv::merge(ch, f);
  f.convertTo(tex, CV_8UC3);
}

void fill(cv::Mat& tex, cv::Rect r, const cv::Vec3f& c) {
  r &= cv::Rect(0, 0, tex.cols, tex.rows);
  if (!r.empty()) tex(r).setTo(cv::Scalar(c[0], c[1], c[2]));
}

// A wall: paint, posters and pictures, a bookshelf, a door; skin-like in proportion to clutter.
cv::Mat wall_texture(cv::Size size, double clutter, Random& rng) {
  const double share = std::clamp(0.1 + 0.6 * clutter, 0.0, 0.9);
  // Warm paint is itself inside the skin rule: only the hardest setting uses it.
  const cv::Vec3f paint =
      clutter >= 0.75 ? (rng.uniform() < 0.5 ? cv::Vec3f(200, 215, 230) : cv::Vec3f(175, 200, 225))
                      : (rng.uniform() < 0.5 ? cv::Vec3f(205, 205, 200) : cv::Vec3f(215, 205, 190));
  cv::Mat tex(size, CV_8UC3, cv::Scalar(paint[0], paint[1], paint[2]));
  const int items = 4 + static_cast<int>(10 * clutter);
  for (int i = 0; i < items; ++i) {
    const int w = rng.integer(size.width / 20, size.width / 6);
    const int h = rng.integer(size.height / 16, size.height / 5);
    const cv::Rect r(rng.integer(0, size.width - w), rng.integer(0, size.height - h), w, h);
    fill(tex, r, pick_mixed(rng, share));
    // A picture inside a frame, or stripes of a poster.
    if (rng.uniform() < 0.5) {
      fill(tex, cv::Rect(r.x + w / 8, r.y + h / 8, w * 3 / 4, h * 3 / 4), pick_mixed(rng, share));
    } else {
      for (int k = 0; k < 4; ++k)
        fill(tex, cv::Rect(r.x, r.y + k * h / 4, w, h / 9), pick_mixed(rng, share));
    }
  }
  // A bookshelf: boards and book spines.
  const int sx = rng.integer(0, size.width / 2), sw = size.width / 4, sy = size.height / 3;
  for (int shelf = 0; shelf < 3; ++shelf) {
    const int y = sy + shelf * size.height / 7;
    fill(tex, cv::Rect(sx, y, sw, 6), kSkinLike[0]);
    for (int x = sx; x < sx + sw;) {
      const int bw = rng.integer(4, 12), bh = rng.integer(size.height / 14, size.height / 9);
      fill(tex, cv::Rect(x, y - bh, bw, bh), pick_mixed(rng, share));
      x += bw + 1;
    }
  }
  // A wooden door.
  const int dw = size.width / 10, dx = rng.integer(size.width / 2, size.width - dw);
  fill(tex, cv::Rect(dx, size.height / 3, dw, size.height),
       clutter >= 0.2 ? kSkinLike[2] : kNonSkin[10]);
  add_texture_noise(tex, rng, 0.08, 0.05);
  return tex;
}

cv::Mat wood_texture(cv::Size size, double clutter, Random& rng) {
  const cv::Vec3f base = clutter >= 0.2 ? pick(rng, {kSkinLike[0], kSkinLike[7], kSkinLike[2]})
                                        : cv::Vec3f(190, 190, 188);
  cv::Mat tex(size, CV_8UC3);
  const cv::Mat warp = value_noise(size, 60, rng);
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      const double grain = std::sin(0.09 * r + 6.0 * warp.at<float>(r, c));
      const float g = static_cast<float>(1.0 + 0.12 * grain * (clutter >= 0.2 ? 1 : 0.2));
      const cv::Vec3f v = base * g;
      tex.at<cv::Vec3b>(r, c) =
          cv::Vec3b(cv::saturate_cast<uint8_t>(v[0]), cv::saturate_cast<uint8_t>(v[1]),
                    cv::saturate_cast<uint8_t>(v[2]));
    }
  }
  add_texture_noise(tex, rng, 0.05, 0.06);
  return tex;
}

TexturedPlane plane(const cv::Vec3d& origin, const cv::Vec3d& e1, const cv::Vec3d& e2, double mm,
                    cv::Mat tex) {
  TexturedPlane p;
  p.origin = origin;
  p.e1 = e1;
  p.e2 = e2;
  p.mm_per_texel = mm;
  p.texture = std::move(tex);
  return p;
}

uint8_t add_material(World& w, const Material& m) {
  w.materials.push_back(m);
  return static_cast<uint8_t>(w.materials.size() - 1);
}

// Small skin-like objects (cardboard, wood, an orange, a figurine): each smaller than a hand.
void add_static_distractors(World& w, Random& rng, int count, cv::Vec3d lo, cv::Vec3d hi) {
  for (int i = 0; i < count; ++i) {
    Material m;
    m.bgr = i % 3 == 2 ? skin_albedo(rng.uniform(0, 0.8)) : pick(rng, kSkinLike);
    m.skin = i % 3 == 2;
    const uint8_t mat = add_material(w, m);
    const cv::Vec3d c(rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]),
                      rng.uniform(lo[2], hi[2]));
    const double s = rng.uniform(20, 42) * c[2] / 1000.0;
    const cv::Matx33d axes = rotate_camera_axes(cv::Matx33d::eye(), rng.uniform(0, 90),
                                                rng.uniform(0, 90), rng.uniform(0, 90));
    if (rng.uniform() < 0.5)
      w.objects.push_back(Primitive::ellipsoid(c, axes, {s, s * 1.3, s}, kLabelDistractor, mat));
    else
      w.objects.push_back(Primitive::box(c, axes, {s, s * 0.8, s * 0.6}, kLabelDistractor, mat));
  }
}

}  // namespace parts

using namespace parts;

namespace {

cv::Mat floor_texture(cv::Size size, Random& rng) {
  cv::Mat tex(size, CV_8UC3, cv::Scalar(90, 95, 100));
  for (int r = 0; r < size.height; r += 40)
    for (int c = (r / 40) % 2 * 40; c < size.width; c += 80)
      fill(tex, cv::Rect(c, r, 40, 40), cv::Vec3f(75, 80, 86));
  add_texture_noise(tex, rng, 0.1, 0.06);
  return tex;
}

cv::Vec3f shade(const cv::Vec3f& albedo, const cv::Vec3d& n, const cv::Vec3d& to_eye,
                const cv::Vec3d& to_light, const Lighting& L, double specular) {
  const double ndl = n.dot(to_light);
  const double diffuse = std::max(0.0, (ndl + 0.25) / 1.25);
  cv::Vec3d h = to_light + to_eye;
  h *= 1.0 / std::max(1e-9, cv::norm(h));
  const double spec = ndl > 0 ? specular * std::pow(std::max(0.0, n.dot(h)), L.shininess) : 0;
  // The ambient (sky and walls) light is cooler than the warm key light, so shadows turn bluish.
  const float a = static_cast<float>(L.ambient), d = static_cast<float>(L.diffuse * diffuse);
  const cv::Vec3f k(a * 1.28f + d * 0.96f, a + d, a * 0.8f + d * 1.03f);
  const float s = static_cast<float>(255 * spec);
  return {(albedo[0] * k[0] + s) * L.tint[0], (albedo[1] * k[1] + s) * L.tint[1],
          (albedo[2] * k[2] + s) * L.tint[2]};
}

cv::Vec3b to8(const cv::Vec3f& c) {
  return {cv::saturate_cast<uint8_t>(c[0]), cv::saturate_cast<uint8_t>(c[1]),
          cv::saturate_cast<uint8_t>(c[2])};
}

// Brightness and redness variation of skin, in hand coordinates (1 mm per texel, tiled).
const cv::Mat& skin_texture() {
  static const cv::Mat tex = [] {
    Random rng(77);
    const cv::Size size(512, 512);
    const cv::Mat b = value_noise(size, 6, rng) * 0.6 + value_noise(size, 1.5, rng) * 0.4;
    const cv::Mat r = value_noise(size, 14, rng);
    cv::Mat out;
    cv::merge(std::vector<cv::Mat>{b, r}, out);
    return out;
  }();
  return tex;
}

uint64_t pixel_hash(uint64_t key, int u, int v) {
  return mix64(key ^ (static_cast<uint64_t>(v) << 32 | static_cast<uint32_t>(u)));
}

}  // namespace

cv::Vec3f skin_albedo(double tone) {
  // Light to dark skin, BGR; every tone sits inside the skin rule when evenly lit.
  static const std::array<cv::Vec3f, 4> kTones = {cv::Vec3f(150, 172, 224),
                                                  cv::Vec3f(110, 140, 198), cv::Vec3f(85, 115, 170),
                                                  cv::Vec3f(60, 80, 120)};
  const double x = std::clamp(tone, 0.0, 1.0) * (kTones.size() - 1);
  const int i = std::min(static_cast<int>(x), static_cast<int>(kTones.size()) - 2);
  const float w = static_cast<float>(x - i);
  return kTones[i] * (1 - w) + kTones[i + 1] * w;
}

World room_world(uint64_t seed, double clutter, bool with_user) {
  Random rng(hash_combine(seed, 0x500Dull));
  World w;
  w.materials.push_back({});
  w.planes.push_back(plane({-2600, -2000, 2800}, {1, 0, 0}, {0, 1, 0}, 4,
                           wall_texture({1300, 1000}, clutter, rng)));
  w.planes.push_back(
      plane({-2600, 1250, 300}, {1, 0, 0}, {0, 0, 1}, 4, floor_texture({1300, 625}, rng)));
  w.planes.push_back(
      plane({-900, 420, 450}, {1, 0, 0}, {0, 0, 1}, 2, wood_texture({900, 600}, clutter, rng)));
  if (with_user) {
    Material shirt;
    shirt.bgr = pick_mixed(rng, 0.2 + 0.5 * clutter);
    shirt.texture = 0.1f;
    const uint8_t m_shirt = add_material(w, shirt);
    Material skin;
    skin.bgr = skin_albedo(rng.uniform(0, 0.8));
    skin.skin = true;
    const uint8_t m_skin = add_material(w, skin);
    Material hair;
    hair.bgr = {25, 35, 50};
    const uint8_t m_hair = add_material(w, hair);
    const cv::Matx33d I = cv::Matx33d::eye();
    const double ux = rng.uniform(-120, 120);
    w.objects.push_back(
        Primitive::ellipsoid({ux, 330, 1250}, I, {215, 330, 130}, kLabelScene, m_shirt));
    w.objects.push_back(
        Primitive::capsule({ux, -90, 1260}, {ux, 20, 1250}, 46, kLabelScene, m_skin));
    w.objects.push_back(
        Primitive::ellipsoid({ux, -175, 1240}, I, {76, 98, 90}, kLabelScene, m_skin));
    w.objects.push_back(
        Primitive::ellipsoid({ux, -225, 1270}, I, {82, 62, 92}, kLabelScene, m_hair));
  }
  add_static_distractors(w, rng, static_cast<int>(std::lround(6 * clutter)), {-1300, -700, 1300},
                         {1300, 380, 2600});
  w.light.to_light = cv::normalize(cv::Vec3d(rng.uniform(-0.6, 0.6), -0.7, -0.6));
  w.light.tint = {static_cast<float>(rng.uniform(0.9, 1.05)), 1.0f,
                  static_cast<float>(rng.uniform(0.97, 1.08))};
  w.light.grad_x = rng.uniform(-0.3, 0.3);
  w.light.grad_y = rng.uniform(-0.2, 0.2);
  return w;
}

std::vector<Primitive> moving_distractors(uint64_t seed, int count, double t, uint8_t material,
                                          bool egocentric) {
  std::vector<Primitive> out;
  Random rng(hash_combine(seed, 0xD157ull));
  for (int i = 0; i < count; ++i) {
    const cv::Vec3d c0 =
        egocentric
            ? cv::Vec3d(rng.uniform(-200, 200), rng.uniform(150, 260), rng.uniform(250, 380))
            : cv::Vec3d(rng.uniform(-300, 300), rng.uniform(-150, 150), rng.uniform(550, 1100));
    const cv::Vec3d amp(rng.uniform(60, 160), rng.uniform(30, 90), rng.uniform(0, 80));
    const cv::Vec3d freq(rng.uniform(0.15, 0.4), rng.uniform(0.15, 0.4), rng.uniform(0.1, 0.3));
    const double r = rng.uniform(22, 34);
    cv::Vec3d c;
    for (int k = 0; k < 3; ++k) c[k] = c0[k] + amp[k] * std::sin(2 * CV_PI * freq[k] * t + i);
    out.push_back(Primitive::ellipsoid(c, rotate_camera_axes(cv::Matx33d::eye(), 20 * t, 0, 30 * i),
                                       {r, r * 1.5, r}, kLabelDistractor, material));
  }
  return out;
}

cv::Mat illumination_gain(const Camera& cam, const Lighting& L) {
  cv::Mat g(cam.height, cam.width, CV_32F);
  const double hw = cam.width / 2.0, hh = cam.height / 2.0, rmax2 = hw * hw + hh * hh;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double x = (u - hw) / hw, y = (v - hh) / hh;
      const double r2 = ((u - hw) * (u - hw) + (v - hh) * (v - hh)) / rmax2;
      g.at<float>(v, u) = static_cast<float>(
          L.level * (1 + 0.5 * L.grad_x * x + 0.5 * L.grad_y * y) * (1 - L.vignette * r2));
    }
  }
  return g;
}

Background bake_background(const World& world, const View& view, const cv::Mat& gain) {
  const Camera& cam = view.cam;
  Background bg;
  bg.buf.reset(cam);
  bg.color.create(cam.height, cam.width, CV_8UC3);
  bg.color.setTo(cv::Scalar(0, 0, 0));
  const cv::Vec3d to_light = view.R * world.light.to_light;
  for (const TexturedPlane& p : world.planes) {
    const cv::Vec3d o = view.R * p.origin + view.t, e1 = view.R * p.e1, e2 = view.R * p.e2;
    cv::Vec3d n = e1.cross(e2);
    // Only the plane's projected rectangle when it lies wholly in front of the camera.
    cv::Rect area(0, 0, cam.width, cam.height);
    const double ext[2] = {p.texture.cols * p.mm_per_texel, p.texture.rows * p.mm_per_texel};
    bool in_front = true;
    double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
    for (int k = 0; k < 4 && in_front; ++k) {
      const cv::Vec3d c = o + e1 * (k % 2 ? ext[0] : 0.0) + e2 * (k / 2 ? ext[1] : 0.0);
      in_front = c[2] > 1;
      const cv::Point2d q = cam.project({c[0], c[1], c[2]});
      u0 = std::min(u0, q.x), v0 = std::min(v0, q.y), u1 = std::max(u1, q.x),
      v1 = std::max(v1, q.y);
    }
    if (in_front)
      area &= cv::Rect(cv::Point(cvFloor(u0) - 2, cvFloor(v0) - 2),
                       cv::Point(cvCeil(u1) + 3, cvCeil(v1) + 3));
    for (int v = area.y; v < area.y + area.height; ++v) {
      for (int u = area.x; u < area.x + area.width; ++u) {
        const cv::Vec3d d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
        const double nd = n.dot(d);
        if (std::abs(nd) < 1e-9) continue;
        const double s = n.dot(o) / nd;
        if (s <= 0 || s >= bg.buf.depth.at<float>(v, u)) continue;
        const cv::Vec3d q = s * d - o;
        const double a = q.dot(e1) / p.mm_per_texel, b = q.dot(e2) / p.mm_per_texel;
        if (a < 0 || b < 0 || a > p.texture.cols - 1 || b > p.texture.rows - 1) continue;
        const int ta = static_cast<int>(a), tb = static_cast<int>(b);
        if (!p.alpha.empty() && p.alpha.at<uint8_t>(tb, ta) == 0) continue;
        const cv::Vec3b t = p.texture.at<cv::Vec3b>(tb, ta);
        cv::Vec3f c(t[0], t[1], t[2]);
        const cv::Vec3d facing = nd > 0 ? -n : n;
        if (!p.emissive)
          c = shade(c, facing, -d * (1.0 / cv::norm(d)), to_light, world.light, 0.02);
        else  // the camera's white balance applies to what a screen emits as well
          c = c.mul(world.light.tint);
        bg.buf.depth.at<float>(v, u) = static_cast<float>(s);
        bg.buf.label.at<uint8_t>(v, u) = p.label;
        bg.buf.normal.at<cv::Vec3f>(v, u) = cv::Vec3f(facing[0], facing[1], facing[2]);
        bg.color.at<cv::Vec3b>(v, u) = to8(c * gain.at<float>(v, u));
      }
    }
  }
  const Rasterizer ras(cam);
  Buffers objects;
  objects.reset(cam);
  objects.depth = bg.buf.depth.clone();
  objects.label = bg.buf.label.clone();
  objects.normal = bg.buf.normal.clone();
  for (const Primitive& p : world.objects) ras.draw(p.transformed(view.R, view.t), objects);
  Background tmp = bg;
  HandShading none;
  shade_foreground(world, view, tmp, objects, cv::Rect(0, 0, cam.width, cam.height), none, gain,
                   bg.color);
  bg.buf = objects;
  return bg;
}

void shade_foreground(const World& world, const View& view, const Background& bg,
                      const Buffers& buf, const cv::Rect& roi_in, const HandShading& hand,
                      const cv::Mat& gain, cv::Mat& color) {
  const Camera& cam = view.cam;
  const cv::Rect roi = roi_in & cv::Rect(0, 0, cam.width, cam.height);
  const cv::Vec3d to_light = view.R * world.light.to_light;
  const cv::Matx33d Rt = hand.pose.R.t();
  const cv::Mat& tex = skin_texture();
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const float* z = buf.depth.ptr<float>(v);
    const float* z0 = bg.buf.depth.ptr<float>(v);
    const uint8_t* lab = buf.label.ptr<uint8_t>(v);
    const uint8_t* mat = buf.material.ptr<uint8_t>(v);
    const cv::Vec3f* nor = buf.normal.ptr<cv::Vec3f>(v);
    cv::Vec3b* out = color.ptr<cv::Vec3b>(v);
    const float* g = gain.ptr<float>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (!(z[u] < z0[u])) continue;
      const cv::Vec3d d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
      const cv::Vec3d eye = -d * (1.0 / cv::norm(d));
      const cv::Vec3d n(nor[u][0], nor[u][1], nor[u][2]);
      cv::Vec3f c;
      const Material& m = world.materials[std::min<size_t>(mat[u], world.materials.size() - 1)];
      if (is_hand_label(lab[u]) || m.skin) {
        cv::Vec3f albedo = is_hand_label(lab[u]) ? hand.albedo : m.bgr;
        float bright = 0, red = 0;
        if (is_hand_label(lab[u])) {
          const cv::Vec3d ph = Rt * (d * z[u] - hand.pose.t) * (1.0 / hand.scale);
          const int tx = static_cast<int>(std::floor(ph[0])) & 511;
          const int ty = static_cast<int>(std::floor(ph[1])) & 511;
          const cv::Vec2f t = tex.at<cv::Vec2f>(ty, tx);
          bright = t[0];
          red = t[1];
        }
        albedo *= 1.0f + 0.12f * bright;
        albedo += cv::Vec3f(-12, -10, 16) * red;
        c = shade(albedo, n, eye, to_light, world.light, world.light.specular);
      } else {
        const float grain =
            1.0f + m.texture * static_cast<float>((pixel_hash(mat[u], u, v) & 255) / 127.5 - 1);
        c = shade(m.bgr * grain, n, eye, to_light, world.light, m.specular);
      }
      out[u] = to8(c * g[u]);
    }
  }
}

void motion_blur(const Background& bg, const Buffers& buf, const cv::Rect& roi_in,
                 cv::Point2d motion, cv::Mat& color) {
  const double len = std::hypot(motion.x, motion.y);
  if (len < 1.0) return;
  const int pad = static_cast<int>(std::ceil(len)) + 2;
  const cv::Rect roi =
      cv::Rect(roi_in.x - pad, roi_in.y - pad, roi_in.width + 2 * pad, roi_in.height + 2 * pad) &
      cv::Rect(0, 0, color.cols, color.rows);
  if (roi.empty()) return;
  const int k = 2 * pad + 1;
  cv::Mat kernel = cv::Mat::zeros(k, k, CV_32F);
  cv::line(kernel, cv::Point(pad, pad) - cv::Point(cvRound(motion.x / 2), cvRound(motion.y / 2)),
           cv::Point(pad, pad) + cv::Point(cvRound(motion.x / 2), cvRound(motion.y / 2)),
           cv::Scalar(1), 1, cv::LINE_AA);
  kernel /= cv::sum(kernel)[0];
  cv::Mat mask;
  cv::compare(buf.depth(roi), bg.buf.depth(roi), mask, cv::CMP_LT);
  cv::Mat m, layer, fg;
  mask.convertTo(m, CV_32F, 1.0 / 255);
  color(roi).convertTo(fg, CV_32FC3);
  cv::Mat m3;
  cv::merge(std::vector<cv::Mat>{m, m, m}, m3);
  layer = fg.mul(m3);
  cv::filter2D(layer, layer, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(m3, m3, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::Mat back;
  bg.color(roi).convertTo(back, CV_32FC3);
  cv::Mat out = back.mul(cv::Scalar::all(1) - m3) + layer;
  out.convertTo(color(roi), CV_8UC3);
}

NoiseTable::NoiseTable(cv::Size size, double sigma, uint64_t seed) : size_(size) {
  const cv::Size big(size.width + 64, size.height + 64);
  cv::RNG rng(seed | 1);
  cv::Mat n(big, CV_32FC3);
  rng.fill(n, cv::RNG::NORMAL, 0, std::max(sigma, 1e-6));
  cv::Mat p = cv::max(n, 0.0), q = cv::max(-n, 0.0);
  p.convertTo(pos_, CV_8UC3);
  q.convertTo(neg_, CV_8UC3);
  unit_.create(big, CV_32F);
  rng.fill(unit_, cv::RNG::NORMAL, 0, 1);
}

void NoiseTable::add_color(cv::Mat& img, uint64_t key) const {
  if (pos_.empty()) return;
  const uint64_t h = mix64(key);
  const cv::Rect r(static_cast<int>(h & 63), static_cast<int>((h >> 8) & 63), img.cols, img.rows);
  cv::add(img, pos_(r), img);
  cv::subtract(img, neg_(r), img);
}

cv::Mat NoiseTable::gaussian(uint64_t key) const {
  const uint64_t h = mix64(key ^ 0xABCDull);
  return unit_(cv::Rect(static_cast<int>(h & 63), static_cast<int>((h >> 8) & 63), size_.width,
                        size_.height));
}

cv::Mat kinect_depth(const Buffers& buf, const DepthModel& model, const NoiseTable& noise,
                     uint64_t key) {
  const int W = buf.depth.cols, H = buf.depth.rows;
  const float fb = static_cast<float>(model.focal_px * model.projector_baseline_mm);
  const float inv_f = static_cast<float>(1.0 / model.focal_px);
  const float zmin = static_cast<float>(model.min_mm), zmax = static_cast<float>(model.max_mm);
  const float k = static_cast<float>(model.noise * 1000.0);
  cv::Mat out(H, W, CV_16U, cv::Scalar(0));
  const cv::Mat g = noise.gaussian(key);
  for (int v = 0; v < H; ++v) {
    const float* z = buf.depth.ptr<float>(v);
    const float* zu = buf.depth.ptr<float>(std::max(v - 1, 0));
    const float* zd = buf.depth.ptr<float>(std::min(v + 1, H - 1));
    const cv::Vec3f* nor = buf.normal.ptr<cv::Vec3f>(v);
    const float* gn = g.ptr<float>(v);
    uint16_t* o = out.ptr<uint16_t>(v);
    const float dy = (v - H * 0.5f) * inv_f;
    float min_up = std::numeric_limits<float>::infinity();
    const uint64_t row_key = mix64(key ^ static_cast<uint64_t>(v) << 20);
    for (int u = W - 1; u >= 0; --u) {
      const float zz = z[u];
      if (!(zz < kInf)) continue;
      // The projector sees this point only if nothing to its right covers the same column.
      const float up = u - fb / zz;
      const bool shadow = up > min_up + 0.5f;
      min_up = std::min(min_up, up);
      if (shadow || zz < zmin || zz > zmax) continue;
      const uint64_t h = mix64(row_key + static_cast<uint64_t>(u));
      const float r = (h & 0xffff) * (1.0f / 65536);
      // Occluding edges: the sensor discards mixed returns.
      const float zl = z[std::max(u - 1, 0)], zr = z[std::min(u + 1, W - 1)];
      const float jump = std::max(std::max(std::abs(zl - zz), std::abs(zr - zz)),
                                  std::max(std::abs(zu[u] - zz), std::abs(zd[u] - zz)));
      if (jump > std::max(25.0f, 0.03f * zz) && r < 0.6f) continue;
      // Grazing surfaces return too little light.
      const float dx = (u - W * 0.5f) * inv_f;
      const float nd = nor[u][0] * dx + nor[u][1] * dy + nor[u][2];
      if (nd * nd < 0.04f * (dx * dx + dy * dy + 1) && r < 0.7f) continue;
      if (((h >> 16) & 0x3ff) < 3) continue;  // random dropouts, 0.3 %
      const float zm = zz * 0.001f - 0.4f;
      const float zn = zz + k * (0.0012f + 0.0019f * zm * zm) * gn[u];
      const float disp = std::nearbyint(8.0f * fb / zn);
      o[u] = cv::saturate_cast<uint16_t>(8.0f * fb / disp);
    }
  }
  return out;
}

void distortion_maps(const cv::Matx33d& K, const cv::Mat& D, cv::Size out, const Camera& ideal,
                     cv::Mat& map_x, cv::Mat& map_y) {
  std::vector<cv::Point2f> pts;
  pts.reserve(static_cast<size_t>(out.area()));
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      pts.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> und;
  cv::undistortPoints(pts, und, K, D, cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-7));
  map_x.create(out, CV_32F);
  map_y.create(out, CV_32F);
  const float dx = static_cast<float>(ideal.cx - K(0, 2)),
              dy = static_cast<float>(ideal.cy - K(1, 2));
  for (int v = 0; v < out.height; ++v) {
    for (int u = 0; u < out.width; ++u) {
      const cv::Point2f& p = und[static_cast<size_t>(v) * out.width + u];
      map_x.at<float>(v, u) = p.x + dx;
      map_y.at<float>(v, u) = p.y + dy;
    }
  }
}

cv::Point2d project_distorted(const cv::Matx33d& K, const cv::Mat& D, const cv::Point3d& p) {
  std::vector<cv::Point3d> in{p};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, out);
  return out[0];
}

}  // namespace hf::synth
