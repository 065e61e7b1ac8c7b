#include "nodes/synth/hand_model.hpp"

#include <cmath>

namespace hf::synth {

const std::array<const char*, kFingers> kFingerNames = {"thumb", "index", "middle", "ring",
                                                        "little"};

namespace {

constexpr double kDeg = CV_PI / 180.0;

cv::Vec3d normalized(const cv::Vec3d& v) {
  return v * (1.0 / cv::norm(v));
}

// The palm: five longitudinal capsules (one per metacarpal ray, the thumb's being the thenar
// capsule), whose union is a slab with a shallow 2 mm groove between rays, like the back of a hand.
struct PalmRay {
  cv::Vec3d top, bottom;
};
constexpr double kPalmRadius = 13.0;
const std::array<PalmRay, 5> kPalmRays = {{
    {{29, 20, 0}, {22, -37, 0}},
    {{14.5, 23, 0}, {11, -39, 0}},
    {{0, 23.5, 0}, {0, -39, 0}},
    {{-14.5, 21, 0}, {-11, -39, 0}},
    {{-28, 14, 0}, {-25, -37, 0}},
}};
constexpr double kThenarRadius = 12.0;
// The wrist is flatter than the forearm: a transverse capsule, then the forearm proper, so that
// neither bulges out of the back of the hand.
const cv::Vec3d kWristA{-16, -58, 0}, kWristB{16, -58, 0};
constexpr double kWristRadius = 14.0;
const cv::Vec3d kForearmStart{0, -88, 0}, kForearmEnd{0, -330, 0};
constexpr double kForearmRadius = 22.0;

// The thumb's rest direction and flexion direction in the hand frame (before abduction).
const cv::Vec3d kThumbRestDir = normalized({0.62, 0.76, 0.18});
cv::Vec3d thumb_flex_dir() {
  const cv::Vec3d v{-0.8, -0.05, 0.6};
  return normalized(v - kThumbRestDir * v.dot(kThumbRestDir));
}

cv::Vec3d rotate_z(const cv::Vec3d& v, double deg) {
  const double c = std::cos(deg * kDeg), s = std::sin(deg * kDeg);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}

}  // namespace

cv::Matx33d rotate_camera_axes(const cv::Matx33d& base, double x_deg, double y_deg, double z_deg) {
  const double cx = std::cos(x_deg * kDeg), sx = std::sin(x_deg * kDeg);
  const double cy = std::cos(y_deg * kDeg), sy = std::sin(y_deg * kDeg);
  const double cz = std::cos(z_deg * kDeg), sz = std::sin(z_deg * kDeg);
  const cv::Matx33d rx(1, 0, 0, 0, cx, -sx, 0, sx, cx);
  const cv::Matx33d ry(cy, 0, sy, 0, 1, 0, -sy, 0, cy);
  const cv::Matx33d rz(cz, -sz, 0, sz, cz, 0, 0, 0, 1);
  return rz * ry * rx * base;
}

cv::Matx33d palm_facing_camera() {
  return cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
}
cv::Matx33d back_facing_camera() {
  return cv::Matx33d(-1, 0, 0, 0, -1, 0, 0, 0, 1);
}

HandAngles open_hand() {
  HandAngles h;
  h.finger[0] = {12, 0, 8, 0};
  h.finger[1] = {7, 5, 6, 4};
  h.finger[2] = {0, 4, 5, 3};
  h.finger[3] = {-6, 5, 6, 4};
  h.finger[4] = {-12, 6, 7, 5};
  return h;
}

HandAngles relaxed_hand() {
  HandAngles h;
  h.finger[0] = {0, 12, 12, 0};
  for (int f = 1; f < kFingers; ++f) h.finger[f] = {0, 15, 22, 12};
  return h;
}

HandAngles pointing_hand() {
  HandAngles h;
  h.finger[0] = {-12, 45, 35, 0};
  h.finger[1] = {2, 3, 4, 2};
  for (int f = 2; f < kFingers; ++f) h.finger[f] = {0, 88, 100, 60};
  return h;
}

FingerAngles hidden_finger(int finger) {
  if (finger == 0) return {-12, 62, 55, 0};
  // A little beyond 90 degrees at the base so the curled finger tucks under the palm; curled
  // fingers spread a little so that they stay behind the palm, not beside it.
  static constexpr double kConverge[kFingers] = {0, 3, 0, -3, -10};
  return {kConverge[finger], 95, 100, 65};
}

HandAngles occlusion_posture(unsigned visible_mask) {
  HandAngles h = open_hand();
  for (int f = 0; f < kFingers; ++f)
    if (!(visible_mask & (1u << f))) h.finger[f] = hidden_finger(f);
  return h;
}

HandAngles lerp(const HandAngles& a, const HandAngles& b, double w) {
  HandAngles h;
  for (int f = 0; f < kFingers; ++f) {
    const FingerAngles &x = a.finger[f], &y = b.finger[f];
    h.finger[f] = {x.abduction + w * (y.abduction - x.abduction), x.base + w * (y.base - x.base),
                   x.middle + w * (y.middle - x.middle), x.top + w * (y.top - x.top)};
  }
  return h;
}

const HandDimensions& default_dimensions() {
  static const HandDimensions d = [] {
    HandDimensions h;
    h.base_joint = {{{36, -8, 14}, {27, 22, 0}, {8.5, 24, 0}, {-10, 21, 0}, {-27, 14, 0}}};
    h.length = {{{32, 28, 0}, {34, 21, 17}, {37, 23, 17}, {35, 22, 17}, {28, 17, 15}}};
    h.radius = {{{10, 9, 0}, {8.6, 7.8, 7.2}, {8.8, 8.0, 7.4}, {8.3, 7.6, 7.0}, {7.4, 6.8, 6.3}}};
    h.rest_splay = {0, 5, 0, -5, -11};
    return h;
  }();
  return d;
}

HandModel::Chain HandModel::chain(int f, const FingerAngles& a) const {
  Chain c;
  const auto& len = dims_.length[f];
  const auto& rad = dims_.radius[f];
  cv::Vec3d d, n;
  if (f == 0) {
    d = rotate_z(kThumbRestDir, -a.abduction);
    n = rotate_z(thumb_flex_dir(), -a.abduction);
  } else {
    const double phi = (dims_.rest_splay[f] + a.abduction) * kDeg;
    d = {std::sin(phi), std::cos(phi), 0};
    n = {0, 0, 1};
  }
  // Flexion stays in the (d, n) plane: each joint rotates the direction towards the palm side.
  const int segments = f == 0 ? 2 : 3;
  const std::array<double, 3> flex = {a.base, a.middle, a.top};
  c.p[0] = dims_.base_joint[f];
  for (int s = 0; s < segments; ++s) {
    const double ct = std::cos(flex[s] * kDeg), st = std::sin(flex[s] * kDeg);
    const cv::Vec3d d2 = ct * d + st * n, n2 = -st * d + ct * n;
    d = d2;
    n = n2;
    const bool last = s == segments - 1;
    c.p[s + 1] = c.p[s] + d * (last ? len[s] - rad[s] : len[s]);
    if (last) c.tip = c.p[s] + d * len[s];
  }
  if (f == 0) c.p[3] = c.p[2];
  return c;
}

HandSkeleton HandModel::skeleton(const HandAngles& angles, const HandPose& pose,
                                 double scale) const {
  auto to_cam = [&](const cv::Vec3d& v) {
    const cv::Vec3d p = pose.R * (v * scale) + pose.t;
    return cv::Point3d(p[0], p[1], p[2]);
  };
  HandSkeleton s;
  s.scale = scale;
  s.palm_center = to_cam({0, 0, 0});
  s.palm_normal = pose.R * cv::Vec3d(0, 0, 1);
  for (int f = 0; f < kFingers; ++f) {
    const Chain c = chain(f, angles.finger[f]);
    // Thumb: base (MCP), middle (IP), IP again, tip; fingers: MCP, PIP, DIP, tip.
    s.joints[f][0] = to_cam(c.p[0]);
    s.joints[f][1] = to_cam(c.p[1]);
    s.joints[f][2] = to_cam(f == 0 ? c.p[1] : c.p[2]);
    s.joints[f][3] = to_cam(c.tip);
  }
  return s;
}

std::vector<Capsule> HandModel::capsules(const HandAngles& angles, const HandPose& pose,
                                         double scale, bool forearm) const {
  auto to_cam = [&](const cv::Vec3d& v) { return cv::Vec3d(pose.R * (v * scale) + pose.t); };
  std::vector<Capsule> out;
  out.reserve(24);
  for (const PalmRay& r : kPalmRays)
    out.push_back({to_cam(r.top), to_cam(r.bottom), kPalmRadius * scale, kLabelPalm});
  out.push_back(
      {to_cam(dims_.thumb_cmc), to_cam(dims_.base_joint[0]), kThenarRadius * scale, kLabelPalm});
  for (int f = 0; f < kFingers; ++f) {
    const Chain c = chain(f, angles.finger[f]);
    const int segments = f == 0 ? 2 : 3;
    const uint8_t label = static_cast<uint8_t>(kLabelFinger0 + f);
    for (int s = 0; s < segments; ++s)
      out.push_back({to_cam(c.p[s]), to_cam(c.p[s + 1]), dims_.radius[f][s] * scale, label});
  }
  if (forearm) {
    out.push_back({to_cam(kWristA), to_cam(kWristB), kWristRadius * scale, kLabelForearm});
    out.push_back(
        {to_cam(kForearmStart), to_cam(kForearmEnd), kForearmRadius * scale, kLabelForearm});
  }
  return out;
}

void to_json(nlohmann::json& j, const FingerAngles& a) {
  j = {{"abduction", a.abduction}, {"base", a.base}, {"middle", a.middle}, {"top", a.top}};
}
void from_json(const nlohmann::json& j, FingerAngles& a) {
  a.abduction = j.value("abduction", 0.0);
  a.base = j.value("base", 0.0);
  a.middle = j.value("middle", 0.0);
  a.top = j.value("top", 0.0);
}
void to_json(nlohmann::json& j, const HandAngles& a) {
  j = nlohmann::json::object();
  for (int f = 0; f < kFingers; ++f) j[kFingerNames[f]] = a.finger[f];
}
void from_json(const nlohmann::json& j, HandAngles& a) {
  for (int f = 0; f < kFingers; ++f)
    if (j.contains(kFingerNames[f])) a.finger[f] = j.at(kFingerNames[f]).get<FingerAngles>();
}
void to_json(nlohmann::json& j, const HandPose& p) {
  j = {{"R",
        {{p.R(0, 0), p.R(0, 1), p.R(0, 2)},
         {p.R(1, 0), p.R(1, 1), p.R(1, 2)},
         {p.R(2, 0), p.R(2, 1), p.R(2, 2)}}},
       {"t", {p.t[0], p.t[1], p.t[2]}}};
}
void from_json(const nlohmann::json& j, HandPose& p) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.R(r, c) = j.at("R").at(r).at(c).get<double>();
  for (int i = 0; i < 3; ++i) p.t[i] = j.at("t").at(i).get<double>();
}

}  // namespace hf::synth
