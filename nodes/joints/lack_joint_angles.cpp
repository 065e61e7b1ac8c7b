#include "nodes/joints/lack_joint_angles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/registry.hpp"

namespace hf::lack {
namespace {

constexpr double kDeg = CV_PI / 180;

cv::Point3f back_project(cv::Point2f p, double z, const JointAnglesParams& k) {
  return {static_cast<float>((p.x - k.cx) * z / k.focal_px),
          static_cast<float>((p.y - k.cy) * z / k.focal_px), static_cast<float>(z)};
}

// Chord direction of the model finger flexed by `base` (degrees from the palm plane).
double chord_of(const std::array<double, 3>& len, double base, double m, double t) {
  const double a[3] = {base, base * m, base * m * t};
  double y = 0, z = 0, cum = 0;
  for (int k = 0; k < 3; ++k) {
    cum += a[k];
    y += len[k] * std::cos(cum * kDeg);
    z += len[k] * std::sin(cum * kDeg);
  }
  return std::atan2(z, y) / kDeg;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

double invert_chord(int finger, double chord_deg, double m, double t) {
  return invert_chord(finger, chord_deg, m, t,
                      phalanx_lengths(default_finger_model().phalanx_mm, finger));
}

double invert_chord(int finger, double chord_deg, double m, double t,
                    const std::array<double, 3>& lengths) {
  // The chord angle grows with the flexion until the finger curls back on itself; that monotone
  // range is tabulated at 0.25 degree steps (once per finger, factors and lengths) and searched.
  struct Table {
    double m = -1, t = -1;
    std::array<double, 3> lengths{};
    std::vector<double> chord;
  };
  thread_local std::array<Table, kFingers> tables;
  Table& tab = tables[finger];
  if (tab.m != m || tab.t != t || tab.lengths != lengths) {
    tab = {m, t, lengths, {}};
    for (double b = -30; b <= 110; b += 0.25) {
      const double c = chord_of(lengths, b, m, t);
      if (!tab.chord.empty() && c < tab.chord.back()) break;
      tab.chord.push_back(c);
    }
  }
  const auto it = std::lower_bound(tab.chord.begin(), tab.chord.end(), chord_deg);
  size_t k = static_cast<size_t>(it - tab.chord.begin());
  if (k == tab.chord.size() || (k > 0 && chord_deg - tab.chord[k - 1] < tab.chord[k] - chord_deg))
    k = k == 0 ? 0 : k - 1;
  return -30 + 0.25 * static_cast<double>(k);
}

JointAngles::JointAngles(const Params& p) : p_(p) {
  finger_model({p_.phalanx_mm, default_finger_model().phalanx_radius_mm, p_.base_joint_mm,
                p_.rest_splay_deg});  // throws ConfigError naming a list of the wrong length
}

NodeSpec JointAngles::spec() {
  return SpecBuilder<JointAngles>("lack_joint_angles", "joints")
      .summary(
          "3D coordinates (joints at the palm depth) and joint angles by Algorithms 8-10, "
          "with a median filter.")
      .reference("Lack 2014, Sec. 3.5.1, Sec. 3.5.2, Algorithms 8-10")
      .input<NumberedFingers>("fingers", "numbered fingers with the palm")
      .output<hf::synth::HandAngles>("angles",
                                     "joint angles (degrees) for hand_model_render; the last "
                                     "estimate (at first the open hand) while there is no hand")
      .output<HandPoseEstimate>("estimate", "palm, fingers, 3D points and angles of the frame")
      .param(&Params::focal_px, "focal_px", "focal length (px)", 1, 10000)
      .param(&Params::cx, "cx", "principal point x (px)", -10000, 10000)
      .param(&Params::cy, "cy", "principal point y (px)", -10000, 10000)
      .param(&Params::thumb_rest_deg, "thumb_rest_deg",
             "the thumb's rest direction in the palm plane, degrees from the hand's distal axis "
             "towards the thumb (the synthetic hand's: 39.2)",
             -180, 180)
      .param(&Params::middle_factor, "middle_factor", "theta3 = this x theta2 (thesis: 0.9)", 0, 2)
      .param(&Params::top_factor, "top_factor", "theta4 = this x theta3", 0, 2)
      .param(&Params::chord_inversion, "chord_inversion",
             "theta2 from the finger model's chord (false: the chord angle itself, as the thesis)")
      .param(&Params::median_window, "median_window", "median over this many frames (1 = off)", 1,
             99)
      .param(&Params::phalanx_mm, "phalanx_mm",
             "the finger model's phalanx lengths (mm), proximal/middle/distal for thumb, index, "
             "middle, ring, little (thumb's third 0); default: the synthetic hand's",
             0, 300)
      .param(&Params::base_joint_mm, "base_joint_mm",
             "the finger model's base joints (x, y, z in mm per finger; the hand frame of "
             "nodes/synth/hand_model.hpp): the image's hand axis for theta1",
             -300, 300)
      .param(&Params::rest_splay_deg, "rest_splay_deg",
             "each finger's rest direction in the palm plane (degrees towards the thumb; the "
             "thumb's entry unused, see thumb_rest_deg): theta1 = 0 there",
             -90, 90)
      .example("- id: angles\n  type: lack_joint_angles\n  inputs: { fingers: kalman.fingers }")
      .check([](const Params& p) {
        return finger_list_issue("phalanx_mm", p.phalanx_mm, 3 * hf::synth::kFingers);
      })
      .build();
}

ImageHandFrame image_hand_frame(const NumberedFingers& nf, const JointAnglesParams& p,
                                const ImageHandFrame& before) {
  ImageHandFrame h;
  std::array<cv::Point2d, kFingers> r, b;
  std::array<bool, kFingers> seen{};
  for (int f = 0; f < kFingers; ++f) {
    seen[f] = nf.finger[f].visible;
    r[f] = cv::Point2d(nf.finger[f].joint - nf.palm.center);
    b[f] = {p.base_joint_mm[3 * f], p.base_joint_mm[3 * f + 1]};
  }
  // Mirror: the base joints' order around the palm centre turns the same way in the image as in
  // the model or the other way.
  double turn = 0;
  int fingers = 0;
  for (int f = 0; f < kFingers; ++f) {
    fingers += seen[f] && f > 0;
    for (int g = f + 1; g < kFingers; ++g)
      if (seen[f] && seen[g]) turn += r[f].cross(r[g]) * (b[f].cross(b[g]) >= 0 ? 1 : -1);
  }
  if (turn == 0 || fingers < 2) return before;  // one finger shows neither: the last frame's
  h.mirrored = turn < 0;
  // Rotation: each visible finger's joint -> tip direction against its rest direction, averaged
  // (circular mean) over the fingers: the hand's axis is where they fan about. (The base joints'
  // angles about the palm centre against the model's were 10-15 degrees off: the joints the
  // detector finds lie on the palm circle, farther out along the fingers than the knuckles.)
  cv::Point2d sum(0, 0);
  for (int f = 1; f < kFingers; ++f) {
    if (!seen[f]) continue;
    const cv::Point2f w = nf.finger[f].tip - nf.finger[f].joint;
    const double rest = p.rest_splay_deg[f] * kDeg;
    const cv::Point2d m(h.mirrored ? -std::sin(rest) : std::sin(rest), std::cos(rest));
    const double a = std::atan2(w.y, w.x) - std::atan2(m.y, m.x);
    sum += cv::Point2d(std::cos(a), std::sin(a));
  }
  h.rotation = std::atan2(sum.y, sum.x);
  h.valid = true;
  return h;
}

cv::Point2d ImageHandFrame::to_model(cv::Point2f v) const {
  const double c = std::cos(-rotation), s = std::sin(-rotation);
  cv::Point2d m(c * v.x - s * v.y, s * v.x + c * v.y);
  if (mirrored) m.x = -m.x;
  return m;
}

HandPoseEstimate estimate_pose(const NumberedFingers& nf, const JointAnglesParams& p) {
  ImageHandFrame frame;
  return estimate_pose(nf, p, frame);
}

HandPoseEstimate estimate_pose(const NumberedFingers& nf, const JointAnglesParams& p,
                               ImageHandFrame& last_frame) {
  HandPoseEstimate e;
  e.palm = nf.palm;
  e.finger = nf.finger;
  const double zp = nf.palm.depth_mm;
  e.palm3d = back_project(nf.palm.center, zp, p);
  const ImageHandFrame frame = image_hand_frame(nf, p, last_frame);
  last_frame = frame;
  for (int f = 0; f < kFingers; ++f) {
    hf::synth::FingerAngles& a = e.angles.finger[f];
    const NumberedFinger& g = nf.finger[f];
    if (!g.visible) {  // Alg. 8-10, hidden finger
      a.abduction = 0;
      a.base = f == 0 ? 45 : 85;
      a.middle = 75;
      a.top = f == 0 ? 0 : 75 * p.top_factor;
      continue;
    }
    e.joint3d[f] = back_project(g.joint, zp, p);
    e.tip3d[f] = back_project(g.tip, g.tip_depth_mm > 0 ? g.tip_depth_mm : zp, p);
    const cv::Point3f d = e.tip3d[f] - e.joint3d[f];
    // theta1 (Alg. 8): the joint -> tip direction in the hand's frame against the finger's rest
    // direction, positive towards the thumb (the ground truth's convention).
    if (frame.valid) {
      const cv::Point2d m = frame.to_model(g.tip - g.joint);
      const double rest = f == 0 ? p.thumb_rest_deg : p.rest_splay_deg[f];
      a.abduction = std::remainder(std::atan2(m.x, m.y) / kDeg - rest, 360.0);
    }
    // Flexion (Alg. 9): the chord's angle out of the palm plane, along the joint's radial
    // direction.
    cv::Point2f radial = g.joint - nf.palm.center;
    const float rn = std::hypot(radial.x, radial.y);
    radial = rn > 0 ? radial / rn : cv::Point2f(0, -1);
    const double along = d.x * radial.x + d.y * radial.y;
    const double chord = std::atan2(std::abs(d.z), along) / kDeg;
    a.base = p.chord_inversion ? invert_chord(f, chord, p.middle_factor, p.top_factor,
                                              phalanx_lengths(p.phalanx_mm, f))
                               : chord;
    a.middle = a.base * p.middle_factor;
    a.top = f == 0 ? 0 : a.middle * p.top_factor;
  }
  return e;
}

void median_filter(std::deque<hf::synth::HandAngles>& history, int window,
                   hf::synth::HandAngles& angles) {
  history.push_back(angles);
  while (static_cast<int>(history.size()) > window) history.pop_front();
  if (history.size() < 2) return;
  std::vector<double> v;
  for (int f = 0; f < kFingers; ++f) {
    double hf::synth::FingerAngles::*fields[4] = {
        &hf::synth::FingerAngles::abduction, &hf::synth::FingerAngles::base,
        &hf::synth::FingerAngles::middle, &hf::synth::FingerAngles::top};
    for (auto field : fields) {
      v.clear();
      for (const auto& h : history) v.push_back(h.finger[f].*field);
      angles.finger[f].*field = median(v);
    }
  }
}

void JointAngles::process(ProcessContext& ctx) {
  const NumberedFingers* nf = ctx.get<NumberedFingers>("fingers");
  if (!nf || !nf->initialised) {
    history_.clear();
    ctx.emit("angles", held_);  // the simulation keeps its last pose while there is no hand
    return;
  }
  HandPoseEstimate e = estimate_pose(*nf, p_, frame_);
  median_filter(history_, p_.median_window, e.angles);
  held_ = e.angles;
  ctx.emit("angles", e.angles);
  ctx.emit("estimate", std::move(e));
}

HF_REGISTER_NODE(JointAngles)

}  // namespace hf::lack
