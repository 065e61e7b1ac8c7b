#include "nodes/synth/display_content.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "nodes/synth/scene_parts.hpp"

namespace hf::synth {

using namespace parts;

namespace {

cv::Scalar sc(const cv::Vec3f& c) {
  return {c[0], c[1], c[2]};
}

cv::Vec3f lerp(const cv::Vec3f& a, const cv::Vec3f& b, double t) {
  return a + (b - a) * static_cast<float>(t);
}

}  // namespace

// A bright outdoor photo (sky, hills, a red tower) or an indoor one (a warm room, a bright window).
cv::Mat photo_texture(cv::Size s, Random& rng) {
  cv::Mat tex(s, CV_8UC3);
  const bool outdoor = rng.uniform() < 0.65;
  const double horizon = rng.uniform(0.4, 0.65);
  const cv::Mat ridge = value_noise({s.width, 1}, s.width / 6.0, rng);
  const cv::Vec3f sky_top(230, 170, 110), sky_low(245, 225, 205), land(70, 135, 105),
      land_dark(40, 80, 70), room(95, 135, 175), room_dark(50, 70, 95);
  for (int r = 0; r < s.height; ++r) {
    cv::Vec3b* row = tex.ptr<cv::Vec3b>(r);
    const double t = static_cast<double>(r) / s.height;
    for (int c = 0; c < s.width; ++c) {
      const double edge = horizon + 0.08 * ridge.at<float>(0, c);
      cv::Vec3f v = outdoor ? (t < edge ? lerp(sky_top, sky_low, t / edge)
                                        : lerp(land, land_dark, (t - edge) / (1 - edge + 1e-9)))
                            : lerp(room, room_dark, t);
      row[c] = cv::Vec3b(cv::saturate_cast<uint8_t>(v[0]), cv::saturate_cast<uint8_t>(v[1]),
                         cv::saturate_cast<uint8_t>(v[2]));
    }
  }
  if (outdoor) {
    const int x = rng.integer(s.width / 5, s.width * 4 / 5), bw = std::max(2, s.width / 60);
    const int top = static_cast<int>(s.height * rng.uniform(0.05, 0.25));
    const cv::Vec3f red(40, 50, 190);
    fill(tex, {x, top, bw, s.height}, red);
    fill(tex, {x + s.width / 12, top, bw, s.height}, red);
    fill(tex, {x - s.width / 40, top + s.height / 10, s.width / 12 + s.width / 20, bw}, red);
    cv::line(tex, {x, top}, {0, static_cast<int>(s.height * horizon)}, sc(red),
             std::max(1, bw / 3));
  } else {  // a room: a bright window, furniture, a table
    const cv::Rect win(rng.integer(0, s.width / 2), rng.integer(0, s.height / 3), s.width / 3,
                       s.height / 2);
    fill(tex, win, {245, 248, 250});
    fill(tex, {win.x + win.width / 2 - 3, win.y, 6, win.height}, {120, 130, 140});
    for (int i = 0; i < 6; ++i)
      fill(tex,
           {rng.integer(0, s.width), rng.integer(s.height / 3, s.height),
            rng.integer(s.width / 12, s.width / 4), rng.integer(s.height / 10, s.height / 3)},
           pick(rng, i % 2 ? kSkinLike : kNonSkin));
    fill(tex, {0, s.height * 3 / 4, s.width, s.height / 4}, {60, 90, 120});
  }
  add_texture_noise(tex, rng, 0.12, 0.08);
  return tex;
}

namespace {

// A dark forest: dark greens, tree trunks, a few lighter patches (the real frames' wallpaper).
cv::Mat forest_wallpaper(cv::Size s, Random& rng) {
  cv::Mat tex(s, CV_8UC3);
  const cv::Mat n1 = value_noise(s, s.width / 10.0, rng), n2 = value_noise(s, s.width / 70.0, rng);
  const cv::Vec3f top(45, 55, 35), bottom(50, 105, 60);
  for (int r = 0; r < s.height; ++r) {
    cv::Vec3b* row = tex.ptr<cv::Vec3b>(r);
    const cv::Vec3f base = lerp(top, bottom, static_cast<double>(r) / s.height);
    for (int c = 0; c < s.width; ++c) {
      const float g =
          std::max(0.15f, 0.7f + 0.45f * n1.at<float>(r, c) + 0.3f * n2.at<float>(r, c));
      const cv::Vec3f v = base * g;
      row[c] = cv::Vec3b(cv::saturate_cast<uint8_t>(v[0]), cv::saturate_cast<uint8_t>(v[1]),
                         cv::saturate_cast<uint8_t>(v[2]));
    }
  }
  const int trunks = rng.integer(5, 12);
  for (int i = 0; i < trunks; ++i) {
    const int x = rng.integer(0, s.width), w = rng.integer(s.width / 150, s.width / 30);
    const cv::Vec3f c = rng.uniform() < 0.3 ? cv::Vec3f(60, 95, 130) : cv::Vec3f(22, 30, 38);
    const int lean = rng.integer(-s.width / 30, s.width / 30);
    cv::line(tex, {x, 0}, {x + lean, s.height}, sc(c), w);
  }
  return tex;
}

// A dark abstract wallpaper: a purple or navy gradient with soft blobs.
cv::Mat dark_wallpaper(cv::Size s, Random& rng) {
  cv::Mat tex(s, CV_8UC3);
  const cv::Vec3f a = rng.uniform() < 0.5 ? cv::Vec3f(90, 30, 45) : cv::Vec3f(80, 45, 20),
                  b(18, 12, 14);
  const cv::Mat n = value_noise(s, s.width / 4.0, rng);
  for (int r = 0; r < s.height; ++r) {
    cv::Vec3b* row = tex.ptr<cv::Vec3b>(r);
    for (int c = 0; c < s.width; ++c) {
      const double t = std::clamp(0.5 * (r + c) / s.width + 0.35 * n.at<float>(r, c), 0.0, 1.0);
      const cv::Vec3f v = lerp(a, b, t);
      row[c] = cv::Vec3b(cv::saturate_cast<uint8_t>(v[0]), cv::saturate_cast<uint8_t>(v[1]),
                         cv::saturate_cast<uint8_t>(v[2]));
    }
  }
  return tex;
}

// The old cartoon desktop's bright wallpaper, with soft blobs.
cv::Mat bright_wallpaper(cv::Size s, Random& rng) {
  const cv::Vec3f wall =
      pick(rng, {cv::Vec3f(230, 190, 150), cv::Vec3f(215, 225, 235), cv::Vec3f(200, 215, 180)});
  cv::Mat tex(s, CV_8UC3);
  for (int r = 0; r < s.height; ++r) {
    const cv::Vec3f c = wall * static_cast<float>(1.05 - 0.12 * r / s.height);
    tex.row(r).setTo(sc(c));
  }
  add_texture_noise(tex, rng, 0.1, 0.0);
  return tex;
}

// A window: title bar with three buttons, an optional sidebar, lines of text, a selected row.
void draw_window(cv::Mat& tex, const cv::Rect& r, bool dark, Random& rng) {
  const int H = tex.rows;
  const cv::Vec3f bg = dark ? cv::Vec3f(38, 35, 35) : cv::Vec3f(246, 246, 246);
  const cv::Vec3f bar = dark ? cv::Vec3f(60, 56, 56) : cv::Vec3f(226, 226, 228);
  const cv::Vec3f text = dark ? cv::Vec3f(175, 175, 175) : cv::Vec3f(105, 105, 105);
  fill(tex, r, bg);
  const int tb = std::max(6, H / 28);
  fill(tex, {r.x, r.y, r.width, tb}, bar);
  for (int k = 0; k < 3; ++k) {
    const cv::Vec3f c = k == 0   ? cv::Vec3f(90, 95, 235)
                        : k == 1 ? cv::Vec3f(60, 190, 240)
                                 : cv::Vec3f(80, 200, 90);
    cv::circle(tex, {r.x + tb * (k + 1) * 3 / 4, r.y + tb / 2}, std::max(1, tb / 4), sc(c), -1);
  }
  int x0 = r.x + tb / 2;
  if (rng.uniform() < 0.5) {
    const int sw = r.width / 4;
    fill(tex, {r.x, r.y + tb, sw, r.height - tb}, dark ? bar * 0.8f : bg * 0.95f);
    for (int y = r.y + tb * 2; y < r.y + r.height - tb; y += tb)
      fill(tex, {r.x + tb / 2, y, rng.integer(sw / 3, sw * 3 / 4), std::max(2, tb / 4)}, text);
    x0 = r.x + sw + tb / 2;
  }
  const int step = std::max(4, H / 45);
  for (int y = r.y + tb + step; y < r.y + r.height - step; y += step) {
    if (rng.uniform() < 0.06) {
      fill(tex, {x0 - tb / 4, y - step / 4, r.x + r.width - x0, step * 3 / 4}, {200, 90, 150});
      continue;
    }
    if (rng.uniform() < 0.15) continue;
    const int len = rng.integer((r.x + r.width - x0) / 5, (r.x + r.width - x0) * 4 / 5);
    fill(tex, {x0, y, len, std::max(2, step / 3)}, text);
  }
}

}  // namespace

// A desktop: wallpaper, menu bar, windows (some dark, some reaching the display's edge), a photo
// window, a dock, date widgets. `kind`: dark, bright or random.
cv::Mat desktop_texture(cv::Size s, const std::string& kind, Random& rng) {
  const double u = rng.uniform();
  const bool dark = kind == "dark" || (kind == "random" && u < 0.65);
  // `bright` asks for a bright desktop throughout: a plain wallpaper and light windows only.
  const bool all_bright = kind == "bright";
  cv::Mat tex =
      !dark ? (all_bright || rng.uniform() < 0.6 ? bright_wallpaper(s, rng) : photo_texture(s, rng))
      : rng.uniform() < 0.7 ? forest_wallpaper(s, rng)
                            : dark_wallpaper(s, rng);
  const int W = s.width, H = s.height;
  const int windows = rng.integer(1, 4);
  for (int i = 0; i < windows; ++i) {
    const bool dm = rng.uniform() < (dark ? 0.75 : all_bright ? 0 : 0.35);
    const int w = rng.integer(W / 4, W * 3 / 5), h = rng.integer(H / 4, H * 2 / 3);
    int x = rng.integer(0, W - w), y = rng.integer(H / 30, H - h);
    const double edge = rng.uniform();
    if (edge < 0.2)
      x = 0;
    else if (edge < 0.4)
      x = W - w;
    else if (edge < 0.5)
      y = H - h;
    draw_window(tex, {x, y, w, h}, dm, rng);
  }
  if (rng.uniform() < (all_bright ? 0 : 0.75)) {  // a photo or a video in its window
    const int w = rng.integer(W / 4, W / 2), h = w * 2 / 3;
    const cv::Rect r(rng.integer(0, W - w), rng.integer(H / 10, std::max(H / 10, H - h)), w, h);
    const cv::Rect in = r & cv::Rect(0, 0, W, H);
    if (in.height > H / 30 + 4) {
      fill(tex, in, {58, 55, 55});
      const cv::Rect pic(in.x, in.y + H / 30, in.width, in.height - H / 30);
      photo_texture(pic.size(), rng).copyTo(tex(pic));
    }
  }
  if (rng.uniform() < (all_bright ? 0 : 0.6)) {  // date widgets at the bottom left
    const int b = H / 9;
    for (int k = 0; k < 2; ++k) {
      const cv::Rect r(W / 60 + k * (b + W / 80), H - b - H / 12, b, b);
      fill(tex, r, {40, 38, 38});
      fill(tex, {r.x + b / 5, r.y + b / 3, b / 6, b / 2}, {235, 235, 235});
      fill(tex, {r.x + b / 2, r.y + b / 3, b / 5, b / 2}, {235, 235, 235});
    }
  }
  if (rng.uniform() < 0.5) {  // a dock
    const int dw = rng.integer(W / 3, W * 2 / 3), dh = H / 16;
    const cv::Rect d((W - dw) / 2, H - dh - H / 150, dw, dh);
    cv::Mat roi = tex(d & cv::Rect(0, 0, W, H));
    roi = roi * 0.5 + cv::Scalar::all(dark ? 40 : 110);
    for (int x = d.x + dh / 6; x + dh * 2 / 3 < d.x + dw; x += dh * 5 / 6)
      fill(tex, {x, d.y + dh / 6, dh * 2 / 3, dh * 2 / 3}, pick(rng, kNonSkin));
  }
  // The menu bar: a bright-ish translucent strip with its items (or a dark one).
  const int mh = std::max(4, H / 34);
  cv::Mat bar = tex(cv::Rect(0, 0, W, mh));
  const bool light_bar = rng.uniform() < 0.7;
  bar = bar * 0.45 + cv::Scalar::all(light_bar ? 120 : 15);
  const cv::Vec3f ink = light_bar ? cv::Vec3f(30, 30, 30) : cv::Vec3f(225, 225, 225);
  for (int x = W / 60; x < W / 2; x += rng.integer(W / 40, W / 14))
    fill(tex, {x, mh / 3, rng.integer(W / 80, W / 30), std::max(1, mh / 3)}, ink);
  for (int x = W - W / 60; x > W * 3 / 4; x -= rng.integer(W / 50, W / 25))
    fill(tex, {x - mh / 2, mh / 4, mh / 2, mh / 2}, ink);
  return tex;
}

// What a TV shows: a full-screen photo or video frame (dark when `kind` asks), sometimes a
// player's bar or the desktop.
cv::Mat tv_texture(cv::Size s, const std::string& kind, Random& rng) {
  if (kind == "bright" || rng.uniform() < 0.35) return desktop_texture(s, kind, rng);
  cv::Mat tex = photo_texture(s, rng);
  const bool dark = kind == "dark" || (kind == "random" && rng.uniform() < 0.4);
  if (dark) tex = tex * 0.35;
  if (rng.uniform() < 0.5) {
    cv::Mat bar = tex(cv::Rect(0, s.height * 7 / 8, s.width, s.height / 8));
    bar = bar * 0.4;
    fill(tex, {s.width / 20, s.height * 15 / 16, s.width * 9 / 10, std::max(2, s.height / 150)},
         {200, 200, 200});
  }
  return tex;
}

// A switched-off screen: near black, with a faint reflection of the room.
cv::Mat off_texture(cv::Size s, Random& rng) {
  cv::Mat tex(s, CV_8UC3, cv::Scalar(16, 15, 15));
  const cv::Mat n = value_noise(s, s.width / 3.0, rng);
  cv::Mat add;
  n.convertTo(add, CV_8U, 9, 10);
  cv::Mat add3;
  cv::merge(std::vector<cv::Mat>{add, add, add}, add3);
  cv::add(tex, add3, tex);
  return tex;
}

// A round overexposed glare spot with a soft halo (a lamp reflected in the display's glass).
void add_glare(cv::Mat& tex, cv::Point2d c, double radius) {
  const int R = static_cast<int>(std::ceil(radius * 3));
  const cv::Rect roi = cv::Rect(cvRound(c.x) - R, cvRound(c.y) - R, 2 * R + 1, 2 * R + 1) &
                       cv::Rect(0, 0, tex.cols, tex.rows);
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    cv::Vec3b* row = tex.ptr<cv::Vec3b>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      const double d2 = ((u - c.x) * (u - c.x) + (v - c.y) * (v - c.y)) / (radius * radius);
      const double a = 330 * std::exp(-d2 * d2) + 70 * std::exp(-d2 / 4);
      for (int k = 0; k < 3; ++k)
        row[u][k] = cv::saturate_cast<uint8_t>(row[u][k] + a * (k == 0 ? 0.95 : 1.0));
    }
  }
}

// Soft reflections on the glass: a low-frequency brightening and sometimes a slanted band.
void add_reflections(cv::Mat& tex, Random& rng, double amp) {
  const cv::Mat n = value_noise(tex.size(), tex.cols / 3.0, rng);
  const bool band = rng.uniform() < 0.45;
  const double ang = rng.uniform(0.7, 1.3), ca = std::cos(ang), sa = std::sin(ang);
  const double off = rng.uniform(0.2, 0.8) * tex.cols, width = rng.uniform(0.05, 0.15) * tex.cols;
  const double band_amp = rng.uniform(0.6, 1.4) * amp;
  for (int v = 0; v < tex.rows; ++v) {
    cv::Vec3b* row = tex.ptr<cv::Vec3b>(v);
    for (int u = 0; u < tex.cols; ++u) {
      double a = amp * 0.5 * (1 + n.at<float>(v, u));
      if (band) {
        const double d = (u * ca + v * sa - off) / width;
        a += band_amp * std::exp(-d * d);
      }
      for (int k = 0; k < 3; ++k) row[u][k] = cv::saturate_cast<uint8_t>(row[u][k] + a);
    }
  }
}

}  // namespace hf::synth
