#include "nodes/synth/sequences.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hf::synth {

uint64_t mix64(uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

uint64_t hash_combine(uint64_t a, uint64_t b) {
  return mix64(a ^ (mix64(b) + 0x632BE59BD9B4E019ull));
}

double Random::gaussian() {
  const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * CV_PI * u2);
}

namespace {

const std::vector<std::string> kKinectSequences = {"occlusion_1", "occlusion_2",  "occlusion_3",
                                                   "occlusion_4", "lateral_bend", "palm_pose"};
const std::vector<std::string> kPointerSequences = {
    "swipe_left", "swipe_right", "swipe_up", "swipe_down", "gestures", "hover", "wander"};
const std::vector<std::string> kEmptySequences = {"no_hand", "distractors"};

// Visible-finger sets as digit strings, Figs. 5.5-5.8.
const std::vector<std::vector<std::string>> kOcclusion = {
    {"01234", "12", "012", "0123", "01234"},
    {"01234", "4", "04", "014", "0124", "01234"},
    {"01234", "01", "014", "0124", "01234"},
    {"01234", "04", "014", "01", "1", "01234"},
};

unsigned mask_of(const std::string& digits) {
  unsigned m = 0;
  for (char c : digits) m |= 1u << (c - '0');
  return m;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// Table 5.1, "Real" rows: theta2 (base), theta3 (middle), theta4 (top) at steps 1..5.
constexpr double kBendTable[5][3] = {
    {90, 84, 86}, {72, 60, 70}, {65, 50, 53}, {52, 40, 41}, {40, 20, 25}};

}  // namespace

std::vector<std::string> sequence_names(SensorKind sensor) {
  std::vector<std::string> out;
  if (sensor == SensorKind::egocentric) {
    out = kPointerSequences;
  } else {
    out = kKinectSequences;
    out.insert(out.end(), kPointerSequences.begin(), kPointerSequences.end());
  }
  out.insert(out.end(), kEmptySequences.begin(), kEmptySequences.end());
  if (sensor == SensorKind::stereo) std::rotate(out.begin(), out.begin() + 5, out.begin() + 6);
  return out;
}

bool is_pointer_sequence(const std::string& name) {
  return std::find(kPointerSequences.begin(), kPointerSequences.end(), name) !=
         kPointerSequences.end();
}

Sequence::Sequence(const SequenceOptions& opt) : opt_(opt) {
  if (opt_.repeat < 1) opt_.repeat = 1;
  if (opt_.fps <= 0) throw std::invalid_argument("fps must be positive");
  const uint64_t name_hash = std::hash<std::string>{}(opt_.name) & 0xffffffffull;
  Random rng(hash_combine(static_cast<uint64_t>(opt_.seed), name_hash));
  tremor_seed_ = rng.next();
  for (int r = 0; r < opt_.repeat; ++r) {
    rep_scale_.push_back(opt_.hand_scale * rng.uniform(0.94, 1.06));
    rep_tone_.push_back(opt_.skin_tone >= 0 ? opt_.skin_tone : rng.uniform(0.0, 0.8));
  }
  for (size_t i = 0; i < kOcclusion.size(); ++i) {
    if (opt_.name != "occlusion_" + std::to_string(i + 1)) continue;
    std::vector<unsigned> states;
    for (const auto& s : kOcclusion[i]) states.push_back(mask_of(s));
    build_occlusion(states, rng);
  }
  if (opt_.name == "lateral_bend") build_lateral_bend(rng);
  if (opt_.name == "palm_pose") build_palm_pose(rng);
  if (is_pointer_sequence(opt_.name)) build_pointer(rng);
  if (opt_.name == "no_hand" || opt_.name == "distractors") build_empty();
  if (segments_.empty()) throw std::invalid_argument("unknown sequence '" + opt_.name + "'");
  duration_ = segments_.back().t0 + segments_.back().dur;
  frames_ =
      opt_.frames > 0 ? opt_.frames : static_cast<int64_t>(std::floor(duration_ * opt_.fps)) + 1;
}

void Sequence::go(const State& to, double dur, bool holding, const std::string& gesture,
                  int gesture_index) {
  Segment s;
  s.t0 = segments_.empty() ? 0.0 : segments_.back().t0 + segments_.back().dur;
  s.dur = dur;
  s.from = last_;
  s.to = to;
  s.gesture = gesture;
  s.gesture_index = gesture_index;
  s.visible = last_visible_;
  s.holding = holding;
  s.rep = rep_;
  segments_.push_back(s);
  last_ = to;
}

void Sequence::build_occlusion(const std::vector<unsigned>& states, Random& rng) {
  for (rep_ = 0; rep_ < opt_.repeat; ++rep_) {
    State s;
    s.base = back_facing_camera();
    s.pos = {rng.uniform(-170, -70), rng.uniform(-10, 50), rng.uniform(740, 860)};
    // Tilting the fingers away from the camera would let it look over the knuckles at the curled
    // fingers: people hold the hand upright or lean it slightly towards the camera.
    s.rot = {rng.uniform(-1, 8), rng.uniform(-5, 5), rng.uniform(-12, 12)};
    s.angles = occlusion_posture(states.front());
    if (rep_ == 0) last_ = s;
    last_visible_ = states.front();
    go(s, rep_ == 0 ? 0.5 : 0.6, rep_ == 0);
    for (size_t i = 1; i < states.size(); ++i) {
      State t = last_;
      t.angles = occlusion_posture(states[i]);
      // Fingers that stay visible move a little, as a person's would.
      for (int f = 0; f < kFingers; ++f) {
        if (!(states[i] & (1u << f))) continue;
        t.angles.finger[f].abduction += rng.uniform(-3, 3);
        t.angles.finger[f].base += rng.uniform(0, 8);
      }
      t.rot += cv::Vec3d(rng.uniform(0, 2), rng.uniform(-2, 2), rng.uniform(-3, 3));
      t.pos += cv::Vec3d(rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(-10, 10));
      hold(rng.uniform(0.8, 1.3));
      last_visible_ = states[i];
      go(t, rng.uniform(0.35, 0.7), false);
    }
    hold(rng.uniform(0.8, 1.3));
  }
}

void Sequence::build_lateral_bend(Random& rng) {
  for (rep_ = 0; rep_ < opt_.repeat; ++rep_) {
    State s;
    s.base = palm_facing_camera();
    s.pos = {rng.uniform(-160, -80), rng.uniform(-10, 40), rng.uniform(760, 840)};
    s.rot = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-6, 6)};
    s.angles = open_hand();
    if (rep_ == 0) last_ = s;
    go(s, rep_ == 0 ? 0.5 : 0.6, rep_ == 0);
    hold(0.5);
    for (const auto& step : kBendTable) {
      State t = last_;
      for (int f = 1; f < kFingers; ++f) t.angles.finger[f] = {0, step[0], step[1], step[2]};
      t.angles.finger[0] = {0, 20, 20, 0};
      go(t, rng.uniform(0.6, 0.9), false);
      hold(rng.uniform(1.0, 1.4));
    }
    State t = last_;
    t.angles = open_hand();
    go(t, 0.6, false);
  }
}

void Sequence::build_palm_pose(Random& rng) {
  for (rep_ = 0; rep_ < opt_.repeat; ++rep_) {
    State s;
    s.base = palm_facing_camera();
    s.angles = open_hand();
    s.pos = {rng.uniform(-10, 10), rng.uniform(10, 30), 300};
    s.rot = {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3)};
    if (rep_ == 0) last_ = s;
    go(s, rep_ == 0 ? 0.3 : 1.0, rep_ == 0);
    hold(rng.uniform(1.2, 1.6));
    State t = last_;
    t.pos = {rng.uniform(-10, 10), rng.uniform(10, 30), 400};
    go(t, 1.0, false);
    hold(rng.uniform(1.2, 1.6));
    const cv::Vec3d rest = last_.rot;
    for (int axis = 0; axis < 3; ++axis) {
      for (double target : {30.0, -30.0, 0.0}) {
        State r = last_;
        r.rot = rest;
        r.rot[axis] += target;
        go(r, target == -30.0 ? 1.6 : 0.9, false);
        hold(0.4);
      }
    }
  }
}

void Sequence::build_pointer(Random& rng) {
  pointer_ = true;
  const std::string& n = opt_.name;
  auto point_state = [&](cv::Point2d p) {
    State s = last_;
    s.angles = pointing_hand();
    s.pointer = {std::clamp(p.x, 0.08, 0.92), std::clamp(p.y, 0.1, 0.9)};
    s.pointer_depth = rng.uniform(60, 110);
    return s;
  };
  auto drift_to = [&](cv::Point2d p, double dur, const std::string& label) {
    go(point_state(p), dur, false, label);
  };
  auto swipe = [&](const std::string& dir) {
    const double len = rng.uniform(0.35, 0.55), dur = rng.uniform(0.18, 0.4);
    cv::Point2d d(dir == "swipe_left"    ? -1
                  : dir == "swipe_right" ? 1
                                         : 0,
                  dir == "swipe_up"     ? -1
                  : dir == "swipe_down" ? 1
                                        : 0);
    const cv::Point2d c(0.5 + rng.uniform(-0.08, 0.08), 0.5 + rng.uniform(-0.08, 0.08));
    const cv::Point2d start = c - d * (len / 2), end = c + d * (len / 2);
    drift_to(start, rng.uniform(0.8, 1.4), "hover");
    hold(rng.uniform(0.5, 1.0), "hover");
    State t = point_state(end);
    t.pointer_depth = last_.pointer_depth;
    go(t, dur, false, dir, swipes_++);
    hold(rng.uniform(0.3, 0.6), "hover");
  };
  auto wander = [&](int moves) {
    for (int i = 0; i < moves; ++i) {
      const double a = rng.uniform(0, 2 * CV_PI), r = rng.uniform(0.05, 0.22);
      drift_to(last_.pointer + cv::Point2d(r * std::cos(a), r * std::sin(a)), rng.uniform(0.5, 1.0),
               "wander");
    }
  };
  last_ = point_state({0.5, 0.55});
  for (rep_ = 0; rep_ < opt_.repeat; ++rep_) {
    if (rep_ == 0) hold(0.5, "hover");
    if (n.rfind("swipe_", 0) == 0) {
      swipe(n);
    } else if (n == "gestures") {
      std::vector<std::string> dirs = {"swipe_left", "swipe_right", "swipe_up", "swipe_down"};
      for (size_t i = dirs.size(); i > 1; --i) std::swap(dirs[i - 1], dirs[rng.integer(0, i - 1)]);
      for (const auto& d : dirs) swipe(d);
      wander(3);
    } else if (n == "hover") {
      hold(rng.uniform(1.5, 2.5), "hover");
      drift_to(last_.pointer + cv::Point2d(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)),
               rng.uniform(1.0, 1.5), "hover");
    } else {
      wander(6);
    }
  }
  rep_ = opt_.repeat - 1;  // the closing hover belongs to the last repetition (its scale, tone)
  hold(0.5, "hover");
}

void Sequence::build_empty() {
  present_ = false;
  moving_distractors_ = opt_.name == "distractors" ? 3 : 0;
  for (rep_ = 0; rep_ < opt_.repeat; ++rep_) hold(3.0);
}

HandFrame Sequence::at(int64_t frame) const {
  const double t = std::min(static_cast<double>(frame) / opt_.fps, duration_);
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double x, const Segment& s) { return x < s.t0 + s.dur; });
  const Segment& s = it == segments_.end() ? segments_.back() : *it;
  const double w = s.dur > 0 ? smoothstep((t - s.t0) / s.dur) : 1.0;

  HandFrame f;
  f.present = present_;
  f.use_pointer = pointer_;
  f.moving_distractors = moving_distractors_;
  f.repetition = s.rep;
  f.scale = rep_scale_[s.rep];
  f.skin_tone = rep_tone_[s.rep];
  f.scripted_visible = s.visible;
  f.holding = s.holding;
  f.gesture = present_ ? s.gesture : "none";
  f.gesture_index = s.gesture_index;
  f.angles = lerp(s.from.angles, s.to.angles, w);
  // Physiological tremor: a few millimetres / tenths of a degree, smooth in time.
  Random tr(tremor_seed_);
  cv::Vec3d jitter(0, 0, 0), jitter_rot(0, 0, 0);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 3; ++i) {
      const double freq = tr.uniform(0.3, 1.6), phase = tr.uniform(0, 2 * CV_PI);
      jitter[i] += 0.8 * std::sin(2 * CV_PI * freq * t + phase);
      jitter_rot[i] += 0.3 * std::sin(2 * CV_PI * freq * 1.3 * t + phase);
    }
  }
  const cv::Vec3d pos = s.from.pos + w * (s.to.pos - s.from.pos) + jitter;
  const cv::Vec3d rot = s.from.rot + w * (s.to.rot - s.from.rot) + jitter_rot;
  f.pose.R = rotate_camera_axes(s.to.base, rot[0], rot[1], rot[2]);
  f.pose.t = pos;
  f.pointer = s.from.pointer + w * (s.to.pointer - s.from.pointer) +
              cv::Point2d(jitter[0], jitter[1]) * 0.002;
  f.pointer_depth = s.from.pointer_depth + w * (s.to.pointer_depth - s.from.pointer_depth);
  f.roll_deg = (f.pointer.x - 0.5) * 12 + jitter_rot[2];
  return f;
}

}  // namespace hf::synth
