#include "nodes/synth/desk_world.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "nodes/synth/display_content.hpp"
#include "nodes/synth/scene_parts.hpp"

namespace hf::synth {

namespace {

using namespace parts;

constexpr double kDeskY = 330;    // the desk top (world y is down, the camera at the origin)
constexpr double kReachMm = 460;  // how far from the eye the hand points (the laptop's distance)
constexpr double kMonitorAspect = 0.5625;

cv::Scalar sc(const cv::Vec3f& c) {
  return {c[0], c[1], c[2]};
}

cv::Vec3f lerp(const cv::Vec3f& a, const cv::Vec3f& b, double t) {
  return a + (b - a) * static_cast<float>(t);
}

// ---------------------------------------------------------------------------------------------
// Flat panels: a lit area (or a picture, a window pane) inside a bezel inside a body edge with
// rounded corners, as one textured plane, and the body behind it as a box.

struct PanelSpec {
  double w = 300, h = 188;                          // lit area, mm
  double left = 2, top = 2, right = 2, bottom = 2;  // bezel, mm
  double rim = 1.5, corner = 6;                     // body edge around the bezel, corner radius
  double depth = 6;                                 // body behind the panel (0 = none), mm
  cv::Vec3f bezel{10, 10, 12}, body{60, 58, 57};
  double mm = 0.25;  // per texel
  bool notch = false;
  bool emissive = true;
  double glare = 0;       // glare spot probability
  double reflection = 0;  // soft reflection amplitude (grey levels)
};

struct Placed {
  std::array<cv::Vec3d, 4> lit, bezel;
  cv::Vec3d normal;
};

// Axes of a panel standing upright, turned by `yaw` and leaning back by `tilt` (degrees).
void panel_axes(double yaw, double tilt, cv::Vec3d& ex, cv::Vec3d& ey) {
  const cv::Matx33d yaw_m = rotate_camera_axes(cv::Matx33d::eye(), 0, yaw, 0);
  const double ct = std::cos(tilt * CV_PI / 180), st = std::sin(tilt * CV_PI / 180);
  ex = yaw_m * cv::Vec3d(1, 0, 0);
  ey = yaw_m * cv::Vec3d(0, ct, -st);
}

cv::Vec2d panel_outer(const PanelSpec& s) {
  return {s.w + s.left + s.right + 2 * s.rim, s.h + s.top + s.bottom + 2 * s.rim};
}

// Adds the panel with its outer top-left corner at `tl`; `content` is resized into the lit area.
Placed add_panel(World& w, const PanelSpec& s, const cv::Mat& content, const cv::Vec3d& tl,
                 const cv::Vec3d& ex, const cv::Vec3d& ey, Random& rng) {
  const auto px = [&](double mm) { return std::max(0, static_cast<int>(std::lround(mm / s.mm))); };
  const int rim = px(s.rim), L = rim + px(s.left), T = rim + px(s.top);
  const int lw = px(s.w), lh = px(s.h);
  const int W = L + lw + px(s.right) + rim, H = T + lh + px(s.bottom) + rim;
  cv::Mat tex(H, W, CV_8UC3, sc(s.body));
  fill(tex, {rim, rim, W - 2 * rim, H - 2 * rim}, s.bezel);
  const cv::Rect lit(L, T, lw, lh);
  cv::resize(content, tex(lit), lit.size(), 0, 0, cv::INTER_AREA);
  if (s.notch) {
    const int nw = lw * 6 / 100, nh = lh * 28 / 1000;
    fill(tex, {L + (lw - nw) / 2, T, nw, nh}, s.bezel);
  }
  if (s.emissive && rng.uniform() < s.glare)
    add_glare(tex, {L + lw * rng.uniform(0.2, 0.8), T + lh * rng.uniform(0.04, 0.4)},
              lw * rng.uniform(0.045, 0.1));
  if (s.reflection > 0) add_reflections(tex, rng, s.reflection * rng.uniform(0.3, 1.0));
  // Against the nearest-texel lookup's aliasing: the texture is minified about 3x.
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 1.1);
  cv::Mat alpha(H, W, CV_8U, cv::Scalar(0));
  const int r = std::min({px(s.corner), W / 2, H / 2});
  fill(alpha, {r, 0, W - 2 * r, H}, {255, 255, 255});
  fill(alpha, {0, r, W, H - 2 * r}, {255, 255, 255});
  for (const cv::Point c : {cv::Point(r, r), cv::Point(W - 1 - r, r),
                            cv::Point(W - 1 - r, H - 1 - r), cv::Point(r, H - 1 - r)})
    cv::circle(alpha, c, r, cv::Scalar(255), -1);
  TexturedPlane p = plane(tl, ex, ey, s.mm, tex);
  p.alpha = alpha;
  p.emissive = s.emissive;
  w.planes.push_back(p);
  const cv::Vec3d ez = ex.cross(ey);
  if (s.depth > 0) {
    Material m;
    m.bgr = s.body;
    m.specular = 0.2f;
    m.texture = 0.02f;
    const cv::Matx33d axes(ex[0], ey[0], ez[0], ex[1], ey[1], ez[1], ex[2], ey[2], ez[2]);
    const double inset = 0.3 * r * s.mm;
    w.objects.push_back(
        Primitive::box(tl + ex * (W * s.mm / 2) + ey * (H * s.mm / 2) + ez * (s.depth / 2 + 0.3),
                       axes, {W * s.mm / 2 - inset, H * s.mm / 2 - inset, s.depth / 2}, kLabelScene,
                       add_material(w, m)));
  }
  Placed out;
  const auto at = [&](double a, double b) { return tl + ex * (a * s.mm) + ey * (b * s.mm); };
  out.lit = {at(L, T), at(L + lw, T), at(L + lw, T + lh), at(L, T + lh)};
  out.bezel = {at(rim, rim), at(W - rim, rim), at(W - rim, H - rim), at(rim, H - rim)};
  out.normal = -ez;
  return out;
}

uint8_t material(World& w, const cv::Vec3f& bgr, float specular = 0.05f, float texture = 0.04f) {
  Material m;
  m.bgr = bgr;
  m.specular = specular;
  m.texture = texture;
  return add_material(w, m);
}

// A textured rectangle lying on a horizontal surface at height y (world), turned by `yaw`.
void add_flat(World& w, const cv::Vec3d& centre, double yaw, double mm, const cv::Mat& tex,
              double tilt = 0) {
  const cv::Matx33d R = rotate_camera_axes(cv::Matx33d::eye(), tilt, yaw, 0);
  const cv::Vec3d e1 = R * cv::Vec3d(1, 0, 0), e2 = R * cv::Vec3d(0, 0, -1);
  w.planes.push_back(
      plane(centre - e1 * (tex.cols * mm / 2) - e2 * (tex.rows * mm / 2), e1, e2, mm, tex));
}

// The laptop's deck: aluminium, the keys as a grid of dark quads with legends, the trackpad.
cv::Mat deck_texture(cv::Size s, const cv::Vec3f& alu, Random& rng) {
  cv::Mat tex(s, CV_8UC3, sc(alu));
  add_texture_noise(tex, rng, 0.03, 0.03);
  const int W = s.width, D = s.height;
  const double x0 = W * 0.08, x1 = W * 0.92, y0 = D * 0.05, y1 = D * 0.5;
  const double px = (x1 - x0) / 14.5, py = (y1 - y0) / 6;
  const cv::Vec3f key(22, 22, 24), legend(140, 140, 140);
  for (int r = 0; r < 6; ++r) {
    const double kh = r == 0 ? py * 0.5 : py * 0.82, y = y0 + r * py;
    double x = x0;
    int k = 0;
    while (x < x1 - px * 0.5) {
      double kw = px * 0.84;
      if (r == 5 && k == 4) kw = px * 5.5;
      if (r >= 2 && r <= 4 && k == 0) kw = px * (1.0 + 0.25 * r);
      const cv::Rect kr(static_cast<int>(x), static_cast<int>(y), static_cast<int>(kw),
                        static_cast<int>(kh));
      fill(tex, kr, key);
      fill(tex,
           {kr.x + kr.width / 5, kr.y + kr.height / 4, std::max(2, kr.width / 6),
            std::max(2, kr.height / 6)},
           legend);
      x += kw + px * 0.16;
      ++k;
    }
  }
  const cv::Rect pad(W * 29 / 100, D * 56 / 100, W * 42 / 100, D * 38 / 100);
  fill(tex, pad, alu * 0.93f);
  cv::rectangle(tex, pad, sc(alu * 0.7f), 1);
  return tex;
}

// A dark keypad: a grid of lighter square keys on a black body.
cv::Mat keypad_texture(cv::Size s) {
  cv::Mat tex(s, CV_8UC3, cv::Scalar(26, 26, 28));
  const int cols = 5, rows = 3;
  const int kw = s.width / (cols + 1), kh = s.height / (rows + 1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      fill(tex,
           {s.width / 12 + c * s.width * 5 / (6 * cols),
            s.height / 8 + r * s.height * 3 / (4 * rows), kw, kh},
           {60, 60, 64});
  return tex;
}

struct Laptop {
  PanelSpec spec;
  cv::Vec3d hinge;
  double yaw = 0, tilt = 15, deck_depth = 230;
  cv::Vec3d ex, ey;
  cv::Vec3d top_left;
  std::array<cv::Vec3d, 4> lit;  // where the lit area is (or would be when open)
};

Laptop plan_laptop(Random& rng) {
  Laptop l;
  PanelSpec& s = l.spec;
  s.w = rng.uniform(285, 330);
  s.h = s.w * rng.uniform(0.62, 0.65);
  const double b = s.w * rng.uniform(0.005, 0.01);
  s.left = s.right = b;
  s.top = b * rng.uniform(1.2, 1.8);
  s.bottom = b * rng.uniform(1.5, 2.5);
  s.rim = rng.uniform(1.0, 2.2);
  s.corner = rng.uniform(4, 9);
  s.depth = 5;
  s.body = rng.uniform() < 0.35
               ? cv::Vec3f(165, 165, 170)
               : cv::Vec3f(62, 60, 59) * static_cast<float>(rng.uniform(0.85, 1.2));
  s.mm = 0.25;
  s.notch = rng.uniform() < 0.7;
  s.glare = 0.5;
  s.reflection = 22;
  l.yaw = rng.uniform(-8, 8);
  l.tilt = rng.uniform(8, 22);
  l.hinge = {rng.uniform(-40, 40), 321, rng.uniform(385, 430)};
  panel_axes(l.yaw, l.tilt, l.ex, l.ey);
  const cv::Vec2d outer = panel_outer(s);
  l.deck_depth = 0.72 * outer[0];
  l.top_left = l.hinge - l.ex * (outer[0] / 2) - l.ey * outer[1] - l.ex.cross(l.ey) * 0.5;
  const auto at = [&](double a, double b2) { return l.top_left + l.ex * a + l.ey * b2; };
  const double L = s.rim + s.left, T = s.rim + s.top;
  l.lit = {at(L, T), at(L + s.w, T), at(L + s.w, T + s.h), at(L, T + s.h)};
  return l;
}

// The deck with its keyboard, and the lid: open and lit, open and off, or closed on the deck.
Placed add_laptop(World& w, Laptop& l, const std::string& mode, const cv::Mat& content,
                  Random& rng) {
  const cv::Vec2d outer = panel_outer(l.spec);
  const cv::Matx33d yaw_m = rotate_camera_axes(cv::Matx33d::eye(), 0, l.yaw, 0);
  const uint8_t m_body = material(w, l.spec.body, 0.2f, 0.02f);
  w.objects.push_back(Primitive::box(l.hinge + yaw_m * cv::Vec3d(0, 9, -l.deck_depth / 2), yaw_m,
                                     {outer[0] / 2, 9, l.deck_depth / 2}, kLabelScene, m_body));
  Placed p;
  p.lit = l.lit;
  if (mode == "closed") {
    w.objects.push_back(Primitive::box(l.hinge + yaw_m * cv::Vec3d(0, -4, -l.deck_depth / 2), yaw_m,
                                       {outer[0] / 2, 4, l.deck_depth / 2}, kLabelScene, m_body));
    p.bezel = p.lit;
    p.normal = -l.ex.cross(l.ey);
    return p;
  }
  const cv::Size ds(static_cast<int>(outer[0] / 0.5), static_cast<int>(l.deck_depth / 0.5));
  add_flat(w, l.hinge + yaw_m * cv::Vec3d(0, -0.3, -l.deck_depth / 2), l.yaw, 0.5,
           deck_texture(ds, l.spec.body, rng));
  PanelSpec s = l.spec;
  if (mode == "off") s.glare = 0;
  return add_panel(w, s, mode == "off" ? off_texture({1200, 750}, rng) : content, l.top_left, l.ex,
                   l.ey, rng);
}

// A desk monitor or TV whose lit area's bottom centre is at `bottom`; on a stand down to `floor_y`
// when that is positive.
Placed add_monitor(World& w, Random& rng, double lit_w, bool tv, const cv::Vec3d& bottom,
                   double yaw, double tilt, const cv::Mat& content, bool lit, double glare,
                   double floor_y) {
  PanelSpec s;
  s.w = lit_w;
  s.h = lit_w * kMonitorAspect;
  const double b = lit_w * (tv ? rng.uniform(0.012, 0.03) : rng.uniform(0.006, 0.014));
  s.left = s.right = s.top = b;
  s.bottom = tv ? b * rng.uniform(1.0, 1.5) : lit_w * rng.uniform(0.012, 0.035);
  s.rim = tv ? rng.uniform(3, 6) : rng.uniform(1, 3);
  s.corner = rng.uniform(2, 6);
  s.depth = tv ? rng.uniform(30, 60) : rng.uniform(25, 40);
  s.body = tv || rng.uniform() < 0.7 ? cv::Vec3f(26, 26, 28) : cv::Vec3f(150, 150, 155);
  s.bezel = tv ? s.body : cv::Vec3f(12, 12, 13);
  s.mm = lit_w / 1200;
  s.glare = lit ? glare : 0;
  s.reflection = lit ? 14 : 0;
  cv::Vec3d ex, ey;
  panel_axes(yaw, tilt, ex, ey);
  const cv::Vec3d tl = bottom - ex * (s.w / 2 + s.left + s.rim) - ey * (s.h + s.top + s.rim);
  const cv::Size cs(1200, static_cast<int>(1200 * kMonitorAspect));
  const Placed p = add_panel(w, s, lit ? content : off_texture(cs, rng), tl, ex, ey, rng);
  if (floor_y > 0) {
    const cv::Vec3d foot = bottom + ey * (s.bottom + s.rim);
    const uint8_t m = material(w, s.body, 0.15f, 0.03f);
    const double z = foot[2] + s.depth / 2 + 10, neck = std::max(10.0, floor_y - foot[1]);
    w.objects.push_back(Primitive::box({foot[0], foot[1] + neck / 2 - 20, z}, cv::Matx33d::eye(),
                                       {28, neck / 2 + 20, 8}, kLabelScene, m));
    w.objects.push_back(Primitive::box({foot[0], floor_y - 4, z - 20}, cv::Matx33d::eye(),
                                       {110, 4, 85}, kLabelScene, m));
  }
  return p;
}

// A picture or a smart display standing on the desk, or hanging on the wall (`on_wall`).
void add_picture(World& w, Random& rng, const cv::Vec3d& bottom, double width, bool on_wall,
                 bool lit) {
  PanelSpec s;
  s.w = width;
  s.h = width * rng.uniform(0.6, 0.8);
  const double mat = width * rng.uniform(0.03, 0.12);
  s.left = s.right = s.top = s.bottom = mat;
  s.rim = width * rng.uniform(0.02, 0.06);
  s.corner = lit ? 8 : 1;
  s.depth = on_wall ? 0 : 25;
  s.bezel =
      lit ? cv::Vec3f(235, 235, 232) : pick(rng, {cv::Vec3f(235, 235, 232), cv::Vec3f(30, 30, 30)});
  s.body =
      lit ? cv::Vec3f(225, 225, 222)
          : pick(rng, {cv::Vec3f(40, 70, 110), cv::Vec3f(25, 25, 25), cv::Vec3f(230, 230, 230)});
  s.mm = width / 400;
  s.emissive = lit;
  cv::Vec3d ex, ey;
  panel_axes(on_wall ? 0 : rng.uniform(-25, 25), on_wall ? 0 : rng.uniform(8, 18), ex, ey);
  const cv::Vec2d outer = panel_outer(s);
  add_panel(w, s, photo_texture({400, static_cast<int>(400 * s.h / s.w)}, rng),
            bottom - ex * (outer[0] / 2) - ey * outer[1], ex, ey, rng);
}

// A window in the wall: bright sky and something outside, a white frame and mullions.
void add_window(World& w, Random& rng, const cv::Vec3d& centre, double width) {
  PanelSpec s;
  s.w = width;
  s.h = width * rng.uniform(0.8, 1.3);
  s.left = s.right = s.top = s.bottom = rng.uniform(35, 60);
  s.rim = 0;
  s.corner = 0;
  s.depth = 0;
  s.bezel = {235, 235, 235};
  s.mm = width / 300;
  const cv::Size cs(300, static_cast<int>(300 * s.h / s.w));
  cv::Mat pane(cs, CV_8UC3);
  for (int r = 0; r < cs.height; ++r)
    pane.row(r).setTo(
        sc(lerp({250, 235, 215}, {245, 240, 235}, static_cast<double>(r) / cs.height)));
  const int horizon = cs.height * rng.integer(55, 80) / 100;
  fill(pane, {0, horizon, cs.width, cs.height - horizon}, {90, 120, 110});
  add_texture_noise(pane, rng, 0.15, 0.05);
  fill(pane, {cs.width / 2 - 6, 0, 12, cs.height}, s.bezel);
  fill(pane, {0, cs.height * rng.integer(30, 50) / 100, cs.width, 12}, s.bezel);
  add_panel(w, s, pane, centre - cv::Vec3d(s.w / 2 + s.left, s.h / 2 + s.top, 0), {1, 0, 0},
            {0, 1, 0}, rng);
}

// Cables lying on the desk: chains of thin capsules wandering towards the image's edge.
void add_cables(World& w, Random& rng, int count, const cv::Vec3d& from) {
  for (int i = 0; i < count; ++i) {
    const uint8_t m = material(
        w, rng.uniform() < 0.75 ? cv::Vec3f(22, 22, 24) : cv::Vec3f(215, 215, 215), 0.3f, 0.02f);
    const double r = rng.uniform(2.0, 3.5);
    cv::Vec3d p(from[0] + rng.uniform(-170, 170), kDeskY - r, from[2] + rng.uniform(-120, 60));
    double heading = rng.uniform() < 0.5 ? rng.uniform(-0.6, 0.6) : CV_PI + rng.uniform(-0.6, 0.6);
    for (int k = 0; k < 7; ++k) {
      heading += rng.uniform(-0.5, 0.5);
      const cv::Vec3d q =
          p + cv::Vec3d(std::cos(heading), 0, std::sin(heading)) * rng.uniform(60, 130);
      w.objects.push_back(Primitive::capsule(p, q, r, kLabelScene, m));
      p = q;
    }
  }
}

// The desk's small things: the keypad, a phone, a hub, a mug, a book, skin-like distractors.
void add_desk_things(World& w, Random& rng, double clutter, bool near_desk) {
  const double side = rng.uniform() < 0.5 ? -1 : 1;
  if (rng.uniform() < 0.75) {  // the keypad
    const cv::Vec3d c(side * rng.uniform(260, 400), kDeskY - 12, rng.uniform(450, 650));
    const double yaw = rng.uniform(-20, 20);
    w.objects.push_back(Primitive::box(c, rotate_camera_axes(cv::Matx33d::eye(), 0, yaw, 0),
                                       {55, 12, 40}, kLabelScene, material(w, {24, 24, 26})));
    add_flat(w, c - cv::Vec3d(0, 12.3, 0), yaw, 0.5, keypad_texture({220, 160}));
  }
  if (rng.uniform() < 0.6) {  // a phone, screen off
    const cv::Vec3d c(-side * rng.uniform(220, 380), kDeskY - 4, rng.uniform(300, 550));
    const double yaw = rng.uniform(-40, 40);
    w.objects.push_back(Primitive::box(c, rotate_camera_axes(cv::Matx33d::eye(), 0, yaw, 0),
                                       {37, 4, 76}, kLabelScene, material(w, {20, 20, 22}, 0.4f)));
    cv::Mat glass(300, 140, CV_8UC3, cv::Scalar(14, 14, 16));
    cv::rectangle(glass, cv::Rect(0, 0, 140, 300), cv::Scalar(70, 70, 72), 3);
    add_flat(w, c - cv::Vec3d(0, 4.3, 0), yaw, 0.5, glass);
  }
  if (rng.uniform() < 0.6) {  // a USB hub
    const cv::Vec3d c(side * rng.uniform(-380, -200), kDeskY - 6, rng.uniform(250, 420));
    w.objects.push_back(
        Primitive::box(c, rotate_camera_axes(cv::Matx33d::eye(), 0, rng.uniform(-30, 30), 0),
                       {55, 6, 18}, kLabelScene, material(w, {120, 118, 118}, 0.3f)));
  }
  if (!near_desk) return;
  Material mug;
  mug.bgr = pick_mixed(rng, 0.3 + 0.5 * clutter);
  const uint8_t m_mug = add_material(w, mug);
  const double mx = rng.uniform() < 0.5 ? rng.uniform(-420, -250) : rng.uniform(250, 420);
  w.objects.push_back(Primitive::capsule({mx, 270, 380}, {mx, 320, 380}, 40, kLabelScene, m_mug));
  Material book;
  book.bgr = pick_mixed(rng, 0.3 + 0.5 * clutter);
  const uint8_t m_book = add_material(w, book);
  w.objects.push_back(Primitive::box(
      {-mx * 1.1, 318, 300}, rotate_camera_axes(cv::Matx33d::eye(), 0, rng.uniform(-30, 30), 0),
      {80, 12, 110}, kLabelScene, m_book));
}

cv::Mat plain_texture(cv::Size s, const cv::Vec3f& c, Random& rng) {
  cv::Mat tex(s, CV_8UC3, sc(c));
  add_texture_noise(tex, rng, 0.08, 0.08);
  return tex;
}

double pitch_towards(const cv::Vec3d& p) {
  return std::atan2(p[1], p[2]) * 180 / CV_PI;
}

cv::Vec3d centre_of(const std::array<cv::Vec3d, 4>& q) {
  return (q[0] + q[1] + q[2] + q[3]) * 0.25;
}

}  // namespace

const std::vector<std::string>& display_styles() {
  static const std::vector<std::string> s = {"laptop", "monitor", "tv", "random", "none"};
  return s;
}

const std::vector<std::string>& wallpaper_kinds() {
  static const std::vector<std::string> s = {"random", "dark", "bright"};
  return s;
}

std::string resolve_display(const std::string& display, uint64_t seed) {
  if (display != "random") return display;
  const double u = Random(hash_combine(seed, 0xD15Bull)).uniform();
  return u < 0.4 ? "laptop" : u < 0.65 ? "monitor" : u < 0.85 ? "tv" : "none";
}

World desk_world(const DeskOptions& o, ScreenGeometry* screen) {
  const std::string style = resolve_display(o.display, o.seed);
  if (style != "laptop" && style != "monitor" && style != "tv" && style != "none")
    throw std::invalid_argument("desk_world: unknown display '" + o.display + "'");
  Random rng(hash_combine(o.seed, 0xDE5Cull));
  World w;
  w.materials.push_back({});
  const bool desk = style != "tv";
  const double tv_z = rng.uniform(1700, 2400);
  const double wall_z = desk ? 1400 : tv_z + 250;  // room for the TV's yaw and body
  w.planes.push_back(plane({-2500, -1800, wall_z}, {1, 0, 0}, {0, 1, 0}, 5,
                           wall_texture({1000, 600}, o.clutter, rng)));
  w.planes.push_back(plane({-1500, kDeskY, 100}, {1, 0, 0}, {0, 0, 1}, 2,
                           wood_texture({1500, 650}, o.clutter, rng)));
  if (!desk)
    w.planes.push_back(plane({-2500, 1000, 0}, {1, 0, 0}, {0, 0, 1}, 5,
                             plain_texture({1000, 560}, {85, 90, 100}, rng)));
  if (desk && rng.uniform() < 0.4)  // a grey felt desk mat
    w.planes.push_back(plane({rng.uniform(-700, -450), kDeskY - 0.4, rng.uniform(150, 250)},
                             {1, 0, 0}, {0, 0, 1}, 2,
                             plain_texture({450, 220}, {95, 95, 98}, rng)));
  // A window and pictures on the wall, off to the sides.
  if (rng.uniform() < 0.5) {
    const double side = rng.uniform() < 0.5 ? -1 : 1;
    add_window(w, rng, {side * rng.uniform(700, 1300), rng.uniform(-600, -200), wall_z - 2},
               rng.uniform(500, 900));
  }
  for (int i = rng.integer(0, 2); i > 0; --i)
    add_picture(w, rng, {rng.uniform(-1200, 1200), rng.uniform(-300, 0), wall_z - 3},
                rng.uniform(250, 500), true, false);

  const std::string& wp = o.wallpaper;
  const cv::Size lit_tex(1200, 750);
  Placed primary;
  std::array<cv::Vec3d, 4> pointing;
  double pitch = 28;
  Laptop laptop = plan_laptop(rng);
  if (style == "laptop" || style == "none") {
    pitch = rng.uniform(18, 30);
    const std::string mode = style == "laptop"     ? "open"
                             : rng.uniform() < 0.6 ? "closed"
                             : rng.uniform() < 0.5 ? "off"
                                                   : "";
    if (!mode.empty())
      primary = add_laptop(w, laptop, mode, desktop_texture(lit_tex, wp, rng), rng);
    else
      primary.lit = primary.bezel = laptop.lit, primary.normal = -laptop.ex.cross(laptop.ey);
    pointing = laptop.lit;
    // The big monitor behind and above, showing a bright photo (switched off when `none`);
    // sometimes cut off by the image's top edge, sometimes wholly in view.
    if (style == "laptop" || rng.uniform() < 0.7) {
      const bool small = rng.uniform() < 0.35;
      const double mw = small ? rng.uniform(480, 540) : rng.uniform(560, 720);
      const double mz = small ? rng.uniform(1100, 1300) : rng.uniform(850, 1150);
      // Its bottom near the laptop lid's top edge (about 0.28 z): often partly behind the lid.
      const double my = std::min(mz * rng.uniform(0.2, 0.3), 290.0);
      const bool lit = style == "laptop";
      const cv::Mat c = rng.uniform() < 0.8 ? photo_texture({1200, 675}, rng)
                                            : desktop_texture({1200, 675}, "bright", rng);
      add_monitor(w, rng, mw, false, {rng.uniform(-200, 200), my, mz}, rng.uniform(-10, 10), 0, c,
                  lit, 0.2, kDeskY);
    }
    if (rng.uniform() < 0.7)  // a smart display on the desk
      add_picture(
          w, rng,
          {(rng.uniform() < 0.5 ? -1 : 1) * rng.uniform(330, 500), kDeskY, rng.uniform(550, 800)},
          rng.uniform(150, 210), false, rng.uniform() < 0.8);
    add_cables(w, rng, rng.integer(1, 3), laptop.hinge);
    add_desk_things(w, rng, o.clutter, true);
  } else if (style == "monitor") {
    const double mw = rng.uniform(500, 620), mz = rng.uniform(620, 800);
    const cv::Vec3d bottom(rng.uniform(-60, 60), rng.uniform(120, 200), mz);
    const cv::Size ct(1200, static_cast<int>(1200 * kMonitorAspect));
    primary = add_monitor(w, rng, mw, false, bottom, rng.uniform(-10, 10), rng.uniform(0, 8),
                          desktop_texture(ct, wp, rng), true, 0.4, kDeskY);
    if (rng.uniform() < 0.5) {  // a second monitor beside it, turned towards the viewer
      const double side = rng.uniform() < 0.5 ? -1 : 1, mw2 = rng.uniform(500, 620);
      add_monitor(w, rng, mw2, false,
                  bottom + cv::Vec3d(side * (mw / 2 + mw2 / 2 + rng.uniform(40, 90)), 0,
                                     rng.uniform(-60, 20)),
                  -side * rng.uniform(15, 30), 0,
                  rng.uniform() < 0.6 ? photo_texture(ct, rng) : desktop_texture(ct, "random", rng),
                  true, 0.2, kDeskY);
    }
    if (rng.uniform() < 0.5)  // the laptop closed on the desk in front
      add_laptop(w, laptop, "closed", cv::Mat(), rng);
    if (rng.uniform() < 0.6)
      add_picture(
          w, rng,
          {(rng.uniform() < 0.5 ? -1 : 1) * rng.uniform(380, 520), kDeskY, rng.uniform(600, 800)},
          rng.uniform(150, 210), false, rng.uniform() < 0.6);
    add_desk_things(w, rng, o.clutter, false);
    pitch = pitch_towards(centre_of(primary.lit)) + rng.uniform(-3, 3);
  } else {  // tv
    const double tw = rng.uniform(950, 1400);
    const cv::Vec3d bottom(rng.uniform(-250, 250), rng.uniform(150, 350), tv_z);
    const cv::Size ct(1200, static_cast<int>(1200 * kMonitorAspect));
    primary = add_monitor(w, rng, tw, true, bottom, rng.uniform(-8, 8), 0, tv_texture(ct, wp, rng),
                          true, 0.45, 0);
    // A sideboard under it, a soundbar, and sometimes a laptop open on the table in front.
    const uint8_t m_board = material(w, pick_mixed(rng, 0.3 + 0.5 * o.clutter));
    w.objects.push_back(Primitive::box({bottom[0], 1000 - 220, tv_z - 250}, cv::Matx33d::eye(),
                                       {tw * 0.7, 220, 200}, kLabelScene, m_board));
    w.objects.push_back(Primitive::box({bottom[0], 1000 - 460, tv_z - 300}, cv::Matx33d::eye(),
                                       {tw * 0.3, 20, 40}, kLabelScene, material(w, {25, 25, 27})));
    if (rng.uniform() < 0.3) {
      Laptop far = laptop;
      const cv::Vec3d shift(rng.uniform() < 0.5 ? -350 : 350, 0, 350);
      far.hinge += shift;
      far.top_left += shift;
      add_laptop(w, far, "open", desktop_texture(lit_tex, "bright", rng), rng);
    }
    pitch = pitch_towards(centre_of(primary.lit)) + rng.uniform(-3, 3);
  }
  if (style == "monitor" || style == "tv") {
    const double s = kReachMm / cv::norm(centre_of(primary.lit));
    for (int i = 0; i < 4; ++i) pointing[i] = primary.lit[i] * s;
  }
  add_static_distractors(w, rng, static_cast<int>(std::lround(4 * o.clutter)), {-600, 150, 450},
                         {600, 300, 900});
  w.light.to_light = cv::normalize(cv::Vec3d(rng.uniform(-0.4, 0.4), -0.9, -0.35));
  // Exposure (the real frames come in low and high exposure) and white balance.
  w.light.level = std::exp(rng.uniform(std::log(0.55), std::log(1.45)));
  w.light.tint = {static_cast<float>(rng.uniform(0.82, 1.1)), 1.0f,
                  static_cast<float>(rng.uniform(0.92, 1.15))};
  w.light.grad_x = rng.uniform(-0.25, 0.25);
  w.light.grad_y = rng.uniform(-0.15, 0.25);
  w.light.vignette = 0.35;
  w.light.drift_amp = rng.uniform(0.02, 0.07);
  w.light.drift_period_s = rng.uniform(4, 12);
  w.light.drift_phase = rng.uniform(0, 2 * CV_PI);
  if (screen) {
    screen->display = primary.lit;
    screen->bezel = primary.bezel;
    screen->normal = primary.normal;
    screen->visible = style != "none";
    screen->style = style;
    screen->pointing = pointing;
    screen->pitch_deg = pitch;
  }
  return w;
}

}  // namespace hf::synth
