#include "nodes/synth/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "nodes/synth/desk_world.hpp"
#include "nodes/synth/sr305_depth.hpp"

namespace hf::synth {

namespace {

constexpr int kHeadMargin = 40;  // extra canvas for the egocentric head motion

SequenceOptions sequence_options(const std::string& name, int64_t seed, int repeat, int64_t frames,
                                 double fps, double hand_scale, double tone) {
  SequenceOptions o;
  o.name = name;
  o.seed = seed;
  o.repeat = repeat;
  o.frames = frames;
  o.fps = fps;
  o.hand_scale = hand_scale;
  o.skin_tone = tone;
  return o;
}

HandPose to_view(const HandPose& p, const View& v) {
  return {v.R * p.R, v.R * p.t + v.t};
}

cv::Point3d to_view(const cv::Point3d& p, const View& v) {
  const cv::Vec3d q = v.R * cv::Vec3d(p.x, p.y, p.z) + v.t;
  return {q[0], q[1], q[2]};
}

// Where the line of sight through the palm centre meets the palm's surface (the thumb and fingers
// are ignored: they may cover the palm, the palm centre is still defined on the palm).
cv::Point3d palm_surface(const std::vector<Capsule>& caps, const cv::Point3d& c) {
  const cv::Vec3d d(c.x / c.z, c.y / c.z, 1);
  double best = std::numeric_limits<double>::infinity();
  for (const Capsule& k : caps) {
    if (k.label != kLabelPalm) continue;
    double s;
    cv::Vec3d n;
    if (intersect(Primitive::capsule(k.a, k.b, k.r, k.label, 0), {0, 0, 0}, d, s, n))
      best = std::min(best, s);
  }
  if (!std::isfinite(best)) return c;
  return {d[0] * best, d[1] * best, best};
}

// The pose that puts the index fingertip at the pointer target on a plane given by its corners
// (top-left, top-right, bottom-right, bottom-left) and normal (towards the viewer).
HandPose pointer_pose(const HandModel& model, const HandFrame& f,
                      const std::array<cv::Vec3d, 4>& quad, const cv::Vec3d& normal,
                      const cv::Matx33d& base) {
  const cv::Vec3d target = quad[0] + f.pointer.x * (quad[1] - quad[0]) +
                           f.pointer.y * (quad[3] - quad[0]) + normal * f.pointer_depth;
  HandPose p;
  p.R = rotate_camera_axes(base, 0, 0, f.roll_deg);
  p.t = {0, 0, 0};
  const cv::Point3d tip = model.skeleton(f.angles, p, f.scale).joints[1][3];
  p.t = target - cv::Vec3d(tip.x, tip.y, tip.z);
  return p;
}

const std::array<cv::Vec3d, 4> kGesturePlane = {
    {{-150, -100, 600}, {150, -100, 600}, {150, 100, 600}, {-150, 100, 600}}};
const cv::Vec3d kGestureNormal{0, 0, -1};

cv::Matx33d room_pointing_base() {
  return rotate_camera_axes(back_facing_camera(), -15, 0, 0);
}

// Per-finger phalanx pixels and hand pixels in a label image.
void count_labels(const cv::Mat& label, std::array<int, kFingers>& fingers, int& hand) {
  fingers.fill(0);
  hand = 0;
  for (int v = 0; v < label.rows; ++v) {
    const uint8_t* l = label.ptr<uint8_t>(v);
    for (int u = 0; u < label.cols; ++u) {
      if (!is_hand_label(l[u])) continue;
      ++hand;
      const int f = l[u] - kLabelFinger0;
      if (f >= 0 && f < kFingers) ++fingers[f];
    }
  }
}

cv::Mat hand_mask(const cv::Mat& label) {
  cv::Mat lo, hi, mask;
  cv::compare(label, kLabelPalm, lo, cv::CMP_GE);
  cv::compare(label, kLabelForearm, hi, cv::CMP_LE);
  cv::bitwise_and(lo, hi, mask);
  return mask;
}

void fill_truth(GroundTruth& g, const HandModel& model, const HandFrame& f, const HandPose& pose,
                const std::vector<Capsule>& caps, const std::array<int, kFingers>& pixels,
                int hand_pixels) {
  g.repetition = f.repetition;
  g.hand_present = f.present && hand_pixels > 0;
  g.gesture = g.hand_present ? f.gesture : "none";
  g.gesture_index = g.hand_present ? f.gesture_index : -1;
  if (!f.present) return;
  const HandSkeleton sk = model.skeleton(f.angles, pose, f.scale);
  g.palm_center_model = sk.palm_center;
  g.palm_center3d = palm_surface(caps, sk.palm_center);
  for (int k = 0; k < kFingers; ++k) {
    g.fingers[k].joints3d = sk.joints[k];
    g.fingers[k].visible_pixels = pixels[k];
    g.fingers[k].visible = pixels[k] >= kMinVisiblePixels;
  }
  g.angles = f.angles;
  g.pose = pose;
  g.hand_scale = f.scale;
  g.scripted_visible = f.scripted_visible;
  g.holding = f.holding;
  g.hand_pixels = hand_pixels;
}

// The canvas margin that covers every distorted pixel's ideal position.
int distortion_margin(const cv::Matx33d& K, const cv::Mat& D, cv::Size size) {
  std::vector<cv::Point2f> border, und;
  for (int u = 0; u < size.width; u += 8) {
    border.emplace_back(u, 0);
    border.emplace_back(u, size.height - 1);
  }
  for (int v = 0; v < size.height; v += 8) {
    border.emplace_back(0, v);
    border.emplace_back(size.width - 1, v);
  }
  border.emplace_back(size.width - 1, size.height - 1);
  cv::undistortPoints(border, und, K, D, cv::noArray(), K);
  double m = 0;
  for (const auto& p : und)
    m = std::max(
        {m, -double(p.x), -double(p.y), p.x - (size.width - 1.0), p.y - (size.height - 1.0)});
  return static_cast<int>(std::ceil(m)) + 4;
}

uint64_t frame_key(int64_t seed, int64_t frame, uint64_t salt) {
  return hash_combine(hash_combine(static_cast<uint64_t>(seed), static_cast<uint64_t>(frame)),
                      salt);
}

// Image motion of the palm centre over the exposure, for motion blur.
cv::Point2d palm_motion(const Sequence& seq, int64_t n, double exposure,
                        const std::function<cv::Point2d(const HandFrame&)>& project) {
  if (exposure <= 0) return {0, 0};
  const HandFrame a = seq.at(std::max<int64_t>(n - 1, 0)), b = seq.at(n + 1);
  if (!a.present || !b.present) return {0, 0};
  return (project(b) - project(a)) * (0.5 * exposure);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

ViewRenderer::ViewRenderer(const World* world, const View& view, double color_noise, uint64_t seed)
    : world_(world), view_(view), ras_(view.cam) {
  gain_ = illumination_gain(view.cam, world->light);
  bg_ = bake_background(*world, view, gain_);
  noise_ = NoiseTable(cv::Size(view.cam.width, view.cam.height), color_noise, seed);
}

cv::Rect ViewRenderer::render(const std::vector<Capsule>& hand, const std::vector<Primitive>& extra,
                              const HandShading& shading, cv::Mat& color) const {
  if (work_.depth.empty()) {
    work_.copy_from(bg_.buf);
  } else if (!dirty_.empty()) {
    bg_.buf.depth(dirty_).copyTo(work_.depth(dirty_));
    bg_.buf.label(dirty_).copyTo(work_.label(dirty_));
    bg_.buf.material(dirty_).copyTo(work_.material(dirty_));
    bg_.buf.normal(dirty_).copyTo(work_.normal(dirty_));
  }
  color = bg_.color.clone();
  cv::Rect hand_rect;
  for (const Capsule& c : hand)
    hand_rect |= ras_.draw(Primitive::capsule(c.a, c.b, c.r, c.label, 0), work_);
  dirty_ = hand_rect;
  for (const Primitive& p : extra) dirty_ |= ras_.draw(p, work_);
  shade_foreground(*world_, view_, bg_, work_, dirty_, shading, gain_, color);
  return hand_rect;
}

cv::Rect ViewRenderer::render(const std::vector<Capsule>& hand, const std::vector<Primitive>& extra,
                              const HandShading& shading, const Background& bg, Buffers& buf,
                              cv::Mat& color) const {
  // Normals and materials are only read where something is drawn this frame, so they need no reset.
  bg.buf.depth.copyTo(buf.depth);
  bg.buf.label.copyTo(buf.label);
  buf.material.create(bg.buf.depth.size(), CV_8U);
  buf.normal.create(bg.buf.depth.size(), CV_32FC3);
  bg.color.copyTo(color);
  cv::Rect hand_rect, all;
  for (const Capsule& c : hand)
    hand_rect |= ras_.draw(Primitive::capsule(c.a, c.b, c.r, c.label, 0), buf);
  all = hand_rect;
  for (const Primitive& p : extra) all |= ras_.draw(p, buf);
  shade_foreground(*world_, view_, bg, buf, all, shading, gain_, color);
  return hand_rect;
}

void ViewRenderer::finish(cv::Mat& color, uint64_t key) const {
  cv::GaussianBlur(color, color, cv::Size(3, 3), 0.6);
  noise_.add_color(color, key);
}

// ---------------------------------------------------------------------------------------------

struct RgbdSensor::Impl {
  RgbdConfig cfg;
  Sequence seq;
  World world;
  Camera cam;
  std::unique_ptr<ViewRenderer> view;
  HandModel model;
  DepthModel depth_model;
  Sr305Model sr305;
  NoiseTable depth_noise;
  uint8_t distractor_material = 0;

  explicit Impl(const RgbdConfig& c)
      : cfg(c),
        seq(sequence_options(c.sequence, c.seed, c.repeat, c.frames, c.fps, c.hand_scale,
                             c.skin_tone)) {
    world = room_world(static_cast<uint64_t>(c.seed), c.clutter, c.user);
    Material m;
    m.bgr = skin_albedo(0.35);
    m.skin = true;
    world.materials.push_back(m);
    distractor_material = static_cast<uint8_t>(world.materials.size() - 1);
    View v;
    v.cam = cam;
    view = std::make_unique<ViewRenderer>(&world, v, c.color_noise,
                                          hash_combine(static_cast<uint64_t>(c.seed), 0xC0));
    depth_model.min_mm = c.min_range_mm;
    depth_model.max_mm = c.max_range_mm;
    depth_model.noise = c.depth_noise_scale;
    sr305.noise_mm *= c.depth_noise_scale;
    depth_model.focal_px = cam.fx;
    depth_noise = NoiseTable(cv::Size(cam.width, cam.height), 0, hash_combine(c.seed, 0xD0));
  }

  HandPose pose_of(const HandFrame& f) const {
    return f.use_pointer
               ? pointer_pose(model, f, kGesturePlane, kGestureNormal, room_pointing_base())
               : f.pose;
  }
};

RgbdSensor::RgbdSensor(const RgbdConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) {}
RgbdSensor::~RgbdSensor() = default;
int64_t RgbdSensor::frames() const {
  return impl_->seq.frames();
}
const Camera& RgbdSensor::camera() const {
  return impl_->cam;
}

SensorFrame RgbdSensor::render(int64_t n) const {
  const Impl& s = *impl_;
  const HandFrame f = s.seq.at(n);
  const HandPose pose = s.pose_of(f);
  const std::vector<Capsule> caps =
      f.present ? s.model.capsules(f.angles, pose, f.scale, s.cfg.forearm) : std::vector<Capsule>{};
  const std::vector<Primitive> extra =
      moving_distractors(static_cast<uint64_t>(s.cfg.seed), f.moving_distractors, n / s.cfg.fps,
                         s.distractor_material, false);
  HandShading shading{skin_albedo(f.skin_tone), pose, f.scale};
  SensorFrame out;
  const cv::Rect rect = s.view->render(caps, extra, shading, out.color);
  const Buffers& buf = s.view->buffers();
  const cv::Point2d motion = palm_motion(s.seq, n, s.cfg.motion_blur, [&](const HandFrame& h) {
    return s.cam.project(s.model.skeleton(h.angles, s.pose_of(h), h.scale).palm_center);
  });
  motion_blur(s.view->background(), buf, rect, motion, out.color);
  s.view->finish(out.color, frame_key(s.cfg.seed, n, 1));
  out.depth =
      s.cfg.depth_noise == "sr305"
          ? sr305_depth(buf, s.depth_model, s.sr305, s.depth_noise, frame_key(s.cfg.seed, n, 2))
          : kinect_depth(buf, s.depth_model, s.depth_noise, frame_key(s.cfg.seed, n, 2));
  out.mask = hand_mask(buf.label);
  std::array<int, kFingers> pixels;
  int hand_pixels;
  count_labels(buf.label, pixels, hand_pixels);
  GroundTruth& g = out.truth;
  g.frame = n;
  g.time_s = n / s.cfg.fps;
  g.sensor = "rgbd";
  g.sequence = s.cfg.sequence;
  fill_truth(g, s.model, f, pose, caps, pixels, hand_pixels);
  if (f.present) {
    g.palm_center2d = s.cam.project(g.palm_center3d);
    for (auto& ft : g.fingers)
      for (int k = 0; k < 4; ++k) ft.joints2d[k] = s.cam.project(ft.joints3d[k]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

struct StereoSensor::Impl {
  StereoConfig cfg;
  Sequence seq;
  StereoRig rig;
  World world;
  std::array<std::unique_ptr<ViewRenderer>, 2> views;
  std::array<cv::Mat, 2> map_x, map_y;
  std::array<cv::Matx33d, 2> K;
  std::array<cv::Mat, 2> D;
  HandModel model;
  uint8_t distractor_material = 0;

  explicit Impl(const StereoConfig& c)
      : cfg(c),
        seq(sequence_options(c.sequence, c.seed, c.repeat, c.frames, c.fps, c.hand_scale,
                             c.skin_tone)),
        rig(make_stereo_rig(c.baseline_mm, c.distortion)) {
    world = room_world(static_cast<uint64_t>(c.seed), c.clutter, false);
    Material m;
    m.bgr = skin_albedo(0.35);
    m.skin = true;
    world.materials.push_back(m);
    distractor_material = static_cast<uint8_t>(world.materials.size() - 1);
    for (int i = 0; i < 2; ++i) {
      K[i] = cv::Matx33d(reinterpret_cast<const double*>((i == 0 ? rig.M1 : rig.M2).data));
      D[i] = i == 0 ? rig.D1 : rig.D2;
      const int margin = distortion_margin(K[i], D[i], rig.size);
      View v;
      v.cam =
          Camera{K[i](0, 0), K[i](1, 1), K[i](0, 2), K[i](1, 2), rig.size.width, rig.size.height}
              .with_margin(margin);
      if (i == 1) {
        v.R = cv::Matx33d(reinterpret_cast<const double*>(rig.R.data));
        v.t = cv::Vec3d(rig.T.at<double>(0), rig.T.at<double>(1), rig.T.at<double>(2));
      }
      views[i] = std::make_unique<ViewRenderer>(
          &world, v, c.color_noise, hash_combine(static_cast<uint64_t>(c.seed), 0xE0 + i));
      distortion_maps(K[i], D[i], rig.size, v.cam, map_x[i], map_y[i]);
    }
  }

  HandPose pose_of(const HandFrame& f) const {
    return f.use_pointer
               ? pointer_pose(model, f, kGesturePlane, kGestureNormal, room_pointing_base())
               : f.pose;
  }
};

StereoSensor::StereoSensor(const StereoConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) {}
StereoSensor::~StereoSensor() = default;
int64_t StereoSensor::frames() const {
  return impl_->seq.frames();
}
const StereoRig& StereoSensor::rig() const {
  return impl_->rig;
}

SensorFrame StereoSensor::render(int64_t n) const {
  const Impl& s = *impl_;
  const HandFrame f = s.seq.at(n);
  const HandPose pose = s.pose_of(f);
  const std::vector<Primitive> extra_world =
      moving_distractors(static_cast<uint64_t>(s.cfg.seed), f.moving_distractors, n / s.cfg.fps,
                         s.distractor_material, false);
  SensorFrame out;
  std::vector<Capsule> caps_left;
  std::array<int, kFingers> pixels{};
  int hand_pixels = 0;
  for (int i = 0; i < 2; ++i) {
    const ViewRenderer& vr = *s.views[i];
    const View& v = vr.view();
    const HandPose pv = to_view(pose, v);
    const std::vector<Capsule> caps =
        f.present ? s.model.capsules(f.angles, pv, f.scale, s.cfg.forearm) : std::vector<Capsule>{};
    if (i == 0) caps_left = caps;
    std::vector<Primitive> extra;
    for (const Primitive& p : extra_world) extra.push_back(p.transformed(v.R, v.t));
    cv::Mat canvas;
    const cv::Rect rect = vr.render(caps, extra, {skin_albedo(f.skin_tone), pv, f.scale}, canvas);
    const Buffers& buf = vr.buffers();
    const cv::Point2d motion = palm_motion(s.seq, n, s.cfg.motion_blur, [&](const HandFrame& h) {
      return v.cam.project(
          to_view(s.model.skeleton(h.angles, s.pose_of(h), h.scale).palm_center, v));
    });
    motion_blur(vr.background(), buf, rect, motion, canvas);
    cv::Mat img, label;
    cv::remap(canvas, img, s.map_x[i], s.map_y[i], cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::remap(buf.label, label, s.map_x[i], s.map_y[i], cv::INTER_NEAREST, cv::BORDER_CONSTANT);
    vr.finish(img, frame_key(s.cfg.seed, n, 10 + i));
    (i == 0 ? out.color : out.right) = img;
    (i == 0 ? out.mask : out.mask_right) = hand_mask(label);
    if (i == 0) count_labels(label, pixels, hand_pixels);
  }
  GroundTruth& g = out.truth;
  g.frame = n;
  g.time_s = n / s.cfg.fps;
  g.sensor = "stereo";
  g.sequence = s.cfg.sequence;
  g.stereo = true;
  fill_truth(g, s.model, f, pose, caps_left, pixels, hand_pixels);
  if (f.present) {
    const View& right = s.views[1]->view();
    g.palm_center2d = project_distorted(s.K[0], s.D[0], g.palm_center3d);
    g.palm_center2d_right = project_distorted(s.K[1], s.D[1], to_view(g.palm_center3d, right));
    for (auto& ft : g.fingers) {
      for (int k = 0; k < 4; ++k) {
        ft.joints2d[k] = project_distorted(s.K[0], s.D[0], ft.joints3d[k]);
        ft.joints2d_right[k] = project_distorted(s.K[1], s.D[1], to_view(ft.joints3d[k], right));
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

struct EgocentricSensor::Impl {
  EgocentricConfig cfg;
  Sequence seq;
  World world;
  ScreenGeometry screen;
  cv::Matx33d K{560, 0, 399.5, 0, 560, 299.5, 0, 0, 1};
  cv::Mat D;
  cv::Size size{800, 600};
  Camera canvas, bake;
  cv::Matx33d R0, hand_base;
  std::unique_ptr<ViewRenderer> view;         // bakes the background on the larger canvas
  std::unique_ptr<ViewRenderer> canvas_view;  // draws the hand over the warped background
  cv::Mat map_x, map_y;
  HandModel model;
  uint8_t distractor_material = 0;
  uint64_t head_seed = 0;
  mutable Background warped;  // per-frame scratch, kept to avoid reallocating
  mutable Buffers work;

  explicit Impl(const EgocentricConfig& c)
      : cfg(c),
        seq(sequence_options(c.sequence, c.seed, c.repeat, c.frames, c.fps, c.hand_scale,
                             c.skin_tone)) {
    D = (cv::Mat_<double>(1, 5) << -0.08, 0.012, 0, 0, 0) * c.distortion;
    world = desk_world({static_cast<uint64_t>(c.seed), c.clutter, c.display, c.wallpaper}, &screen);
    Material m;
    m.bgr = skin_albedo(0.35);
    m.skin = true;
    world.materials.push_back(m);
    distractor_material = static_cast<uint8_t>(world.materials.size() - 1);
    canvas = Camera{K(0, 0), K(1, 1), K(0, 2), K(1, 2), size.width, size.height}.with_margin(
        distortion_margin(K, D, size));
    bake = canvas.with_margin(kHeadMargin);
    R0 = rotate_camera_axes(cv::Matx33d::eye(), screen.pitch_deg, 0, 0);
    // The hand keeps the orientation it has to the camera at the laptop's 28 degree pitch.
    hand_base = R0.t() * rotate_camera_axes(cv::Matx33d::eye(), 28, 0, 0) *
                rotate_camera_axes(back_facing_camera(), -40, -12, -10);
    View v;
    v.cam = bake;
    v.R = R0;
    view = std::make_unique<ViewRenderer>(&world, v, c.color_noise,
                                          hash_combine(static_cast<uint64_t>(c.seed), 0xF0));
    v.cam = canvas;
    canvas_view = std::make_unique<ViewRenderer>(&world, v, 0, 0);
    distortion_maps(K, D, size, canvas, map_x, map_y);
    head_seed = hash_combine(static_cast<uint64_t>(c.seed), 0x4EAD);
  }

  // Small smooth head rotations (degrees) of a head-mounted camera.
  cv::Matx33d head(double t) const {
    Random r(head_seed);
    cv::Vec3d a(0, 0, 0);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i)
        a[i] += 0.45 * cfg.head_motion *
                std::sin(2 * CV_PI * r.uniform(0.1, 0.7) * t + r.uniform(0, 6.3));
    return rotate_camera_axes(cv::Matx33d::eye(), a[0], a[1], a[2]);
  }

  HandPose pose_of(const HandFrame& f) const {
    if (!f.use_pointer) return f.pose;
    return pointer_pose(model, f, screen.pointing, screen.normal, hand_base);
  }
};

EgocentricSensor::EgocentricSensor(const EgocentricConfig& cfg)
    : impl_(std::make_unique<Impl>(cfg)) {}
EgocentricSensor::~EgocentricSensor() = default;
int64_t EgocentricSensor::frames() const {
  return impl_->seq.frames();
}
cv::Matx33d EgocentricSensor::camera_matrix() const {
  return impl_->K;
}
cv::Mat EgocentricSensor::distortion() const {
  return impl_->D.clone();
}

SensorFrame EgocentricSensor::render(int64_t n) const {
  const Impl& s = *impl_;
  const HandFrame f = s.seq.at(n);
  const double t = n / s.cfg.fps;
  const cv::Matx33d dR = s.head(t);
  View v;
  v.cam = s.canvas;
  v.R = dR * s.R0;
  // Under a pure rotation the static background maps by a homography: warp the baked canvas.
  const cv::Matx33d H = s.canvas.K() * dR * s.bake.K().inv();
  const Background& baked = s.view->background();
  Background& bg = s.warped;
  const cv::Size cs(s.canvas.width, s.canvas.height);
  cv::warpPerspective(baked.color, bg.color, H, cs, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::warpPerspective(baked.buf.depth, bg.buf.depth, H, cs, cv::INTER_NEAREST,
                      cv::BORDER_REPLICATE);
  cv::warpPerspective(baked.buf.label, bg.buf.label, H, cs, cv::INTER_NEAREST,
                      cv::BORDER_REPLICATE);

  const HandPose pose_w = s.pose_of(f);
  const HandPose pose = to_view(pose_w, v);
  const std::vector<Capsule> caps =
      f.present ? s.model.capsules(f.angles, pose, f.scale, s.cfg.forearm) : std::vector<Capsule>{};
  std::vector<Primitive> extra;
  for (const Primitive& p : moving_distractors(
           static_cast<uint64_t>(s.cfg.seed), f.moving_distractors, t, s.distractor_material, true))
    extra.push_back(p.transformed(v.R, v.t));
  Buffers& buf = s.work;
  cv::Mat img;
  const cv::Rect rect =
      s.canvas_view->render(caps, extra, {skin_albedo(f.skin_tone), pose, f.scale}, bg, buf, img);
  const cv::Point2d motion = palm_motion(s.seq, n, s.cfg.motion_blur, [&](const HandFrame& h) {
    const HandPose p = to_view(s.pose_of(h), v);
    return s.canvas.project(s.model.skeleton(h.angles, p, h.scale).joints[1][3]);
  });
  motion_blur(bg, buf, rect, motion, img);
  SensorFrame out;
  cv::Mat label;
  cv::remap(img, out.color, s.map_x, s.map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::remap(buf.label, label, s.map_x, s.map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  const Lighting& L = s.world.light;
  if (L.drift_amp > 0)
    out.color.convertTo(
        out.color, -1,
        1 + L.drift_amp * std::sin(2 * CV_PI * t / L.drift_period_s + L.drift_phase));
  s.view->finish(out.color, frame_key(s.cfg.seed, n, 20));
  out.mask = hand_mask(label);
  std::array<int, kFingers> pixels;
  int hand_pixels;
  count_labels(label, pixels, hand_pixels);

  GroundTruth& g = out.truth;
  g.frame = n;
  g.time_s = t;
  g.sensor = "egocentric";
  g.sequence = s.cfg.sequence;
  g.egocentric = true;
  g.screen_visible = s.screen.visible;
  g.display = s.screen.style;
  auto proj = [&](const cv::Vec3d& w) {
    const cv::Vec3d q = v.R * w;
    return project_distorted(s.K, s.D, {q[0], q[1], q[2]});
  };
  for (int i = 0; i < 4; ++i) {
    g.screen_corners[i] = proj(s.screen.display[i]);
    g.bezel_corners[i] = proj(s.screen.bezel[i]);
  }
  fill_truth(g, s.model, f, pose, caps, pixels, hand_pixels);
  if (f.present) {
    g.palm_center2d = project_distorted(s.K, s.D, g.palm_center3d);
    for (auto& ft : g.fingers)
      for (int k = 0; k < 4; ++k) ft.joints2d[k] = project_distorted(s.K, s.D, ft.joints3d[k]);
  }
  return out;
}

}  // namespace hf::synth
