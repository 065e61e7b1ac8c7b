#include "nodes/joints/lack_finger_numbering.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "core/registry.hpp"

namespace hf::lack {
namespace {

double angle_of(cv::Point2f p, const PalmCircle& palm) {
  return std::atan2(p.y - palm.center.y, p.x - palm.center.x);
}

// Signed difference a - b wrapped to (-pi, pi].
double wrap(double a) {
  while (a > CV_PI) a -= 2 * CV_PI;
  while (a <= -CV_PI) a += 2 * CV_PI;
  return a;
}

// The widest circular gap between the observations' joints around the palm centre (radians).
double widest_gap(const std::vector<FingerObservation>& obs, const PalmCircle& palm) {
  std::vector<double> a;
  for (const FingerObservation& o : obs) a.push_back(angle_of(o.joint, palm));
  std::sort(a.begin(), a.end());
  double widest = a.empty() ? 0 : a.front() + 2 * CV_PI - a.back();
  for (size_t i = 1; i < a.size(); ++i) widest = std::max(widest, a[i] - a[i - 1]);
  return widest;
}

// Radians of assignment cost per radian of turn: breaks ties between equally good turns.
constexpr double kTurnTieBreak = 0.05;
// How much better (radians of summed joint-angle distance) the observations must lie on the map
// turned by their best fit than by the centroids' turn before the centroids are not followed.
constexpr double kTurnMargin = 0.2;
// The mean joint-angle distance to the map (radians, 20 degrees: more than half the spacing of two
// neighbouring joints) up to which the centroids' turn is followed anyway.
constexpr double kFollowRad = 20 * CV_PI / 180;
// In judging a turn an observation costs at most this (radians): one that fits no joint (the
// forearm before the wrist sector drops it) is no evidence for or against a turn.
constexpr double kOutlierRad = 45 * CV_PI / 180;

NumberedFinger from_obs(const FingerObservation& o) {
  return {true, o.tip, o.joint, o.centroid, o.tip_depth_mm};
}

}  // namespace

NodeSpec FingerNumbering::spec() {
  return SpecBuilder<FingerNumbering>("lack_finger_numbering", "joints")
      .summary(
          "Finger numbering: five-finger initialisation, centroid tracking, polygon test, "
          "joint-map reassignment of reappearing fingers, order check.")
      .reference("Lack 2014, Sec. 3.4.4, Algorithms 5-7, Fig. 3.18")
      .input<BaseJoints>("joints", "this frame's fingers")
      .input<PalmCircle>("palm", "the palm")
      .output<NumberedFingers>("fingers", "fingers 0 thumb .. 4 little")
      .param(&Params::track_px, "track_px", "a centroid moving less than this is the same finger",
             1, 500)
      .choice(&Params::thumb_side, "thumb_side",
              "where the thumb is at initialisation (auto: the end with the wider gap)",
              {"auto", "left", "right"})
      .param(&Params::lost_frames, "lost_frames", "frames without a palm before forgetting", 0,
             1000)
      .param(&Params::settle_frames, "settle_frames",
             "frames after reappearing during which the joint map may still renumber a finger", 0,
             100)
      .param(&Params::hide_settling, "hide_settling",
             "report a finger without a number (not visible) until it has been out for "
             "settle_frames frames, instead of a provisional number")
      .param(&Params::wrist_sector_deg, "wrist_sector_deg",
             "clusters within a sector this wide centred on the wrist direction are not fingers "
             "(degrees; 0: off)",
             0, 360)
      .param(&Params::min_wrist_gap_deg, "min_wrist_gap_deg",
             "an initialisation needs a gap of at least this between two neighbouring fingers' "
             "joints (the wrist; degrees; the five base joints lie on one side of the palm, so a "
             "narrower gap means one of the five is no finger, e.g. the forearm)",
             0, 360)
      .param(&Params::fps, "fps",
             "frame rate the frame counts (settle_frames, lost_frames) are at: frames further "
             "apart in media time count as the frames between them",
             0.001, 1e6)
      .example(
          "- id: numbering\n  type: lack_finger_numbering\n"
          "  inputs: { joints: joints.joints, palm: palm.palm }")
      .build();
}

void FingerNumbering::reset() {
  forget();
  timed_ = false;
  last_time_s_ = 0;
  elapsed_ = 1;
}

void FingerNumbering::forget() {
  initialised_ = false;
  direction_ = 0;
  missing_ = 0;
  finger_ = {};
  map_angle_ = {};
  age_ = {};
  wrist_angle_ = wrist_half_gap_ = 0;
}

void FingerNumbering::initialise(const std::vector<FingerObservation>& obs,
                                 const PalmCircle& palm) {
  std::vector<int> idx(obs.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<double> a(obs.size());
  for (size_t i = 0; i < obs.size(); ++i) a[i] = angle_of(obs[i].joint, palm);
  std::sort(idx.begin(), idx.end(), [&](int x, int y) { return a[x] < a[y]; });
  // Start after the widest circular gap: the wrist lies there, not between two fingers.
  const int n = static_cast<int>(idx.size());
  int start = 0;
  double widest = -1;
  for (int i = 0; i < n; ++i) {
    const double gap = wrap(a[idx[i]] - a[idx[(i + n - 1) % n]]);
    const double g = gap <= 0 ? gap + 2 * CV_PI : gap;
    if (g > widest) widest = g, start = i;
  }
  std::rotate(idx.begin(), idx.begin() + start, idx.end());
  // Along increasing angle: the ends are idx[0] and idx[4].
  int dir = direction_;
  if (!initialised_ || dir == 0) {
    if (p_.thumb_side == "left" || p_.thumb_side == "right") {
      const bool first_is_left = obs[idx[0]].joint.x < obs[idx[n - 1]].joint.x;
      dir = (first_is_left == (p_.thumb_side == "left")) ? 1 : -1;
    } else {
      const double g_first = std::abs(wrap(a[idx[1]] - a[idx[0]]));
      const double g_last = std::abs(wrap(a[idx[n - 1]] - a[idx[n - 2]]));
      dir = g_first >= g_last ? 1 : -1;
    }
  }
  if (dir < 0) std::reverse(idx.begin(), idx.end());
  for (int k = 0; k < kFingers; ++k) {
    finger_[k] = from_obs(obs[idx[k]]);
    map_angle_[k] = a[idx[k]];
    age_[k] = p_.settle_frames;
  }
  // The wrist: the middle of the widest gap, i.e. of the gap between the thumb and the little
  // finger that does not hold the other fingers.
  wrist_angle_ = wrap(a[idx[0]] - dir * widest / 2);
  wrist_half_gap_ = widest / 2;
  direction_ = dir;
  initialised_ = true;
}

double FingerNumbering::turn_of(const std::vector<FingerObservation>& obs,
                                const std::array<int, kFingers>& match,
                                const PalmCircle& palm) const {
  // Not the thumb: its base joint moves with the thumb itself (its PCA axis turns by tens of
  // degrees as it flexes and abducts, more than the hand turns between two initialisations).
  double sx = 0, sy = 0;
  for (int f = 1; f < kFingers; ++f)
    if (match[f] >= 0 && age_[f] >= p_.settle_frames) {
      const double d = wrap(angle_of(obs[match[f]].joint, palm) - map_angle_[f]);
      sx += std::cos(d), sy += std::sin(d);
    }
  return (sx == 0 && sy == 0) ? 0 : std::atan2(sy, sx);
}

bool FingerNumbering::turn_known(const std::array<int, kFingers>& match) const {
  for (int f = 1; f < kFingers; ++f)
    if (match[f] >= 0 && age_[f] >= p_.settle_frames) return true;
  return false;
}

double FingerNumbering::assignment(const std::vector<FingerObservation>& obs,
                                   const std::vector<int>& fingers, const std::vector<int>& fresh,
                                   const PalmCircle& palm, double turn,
                                   std::vector<std::pair<int, int>>* pairs, double cap) const {
  if (fresh.empty() || fingers.empty()) return 0;
  // Every injective map of the fewer onto the more; the cheapest.
  const bool more_fresh = fresh.size() > fingers.size();
  std::vector<int> big = more_fresh ? fresh : fingers;
  const std::vector<int>& small = more_fresh ? fingers : fresh;
  std::sort(big.begin(), big.end());
  double best = 1e18;
  std::vector<int> best_big;
  do {
    double cost = 0;
    for (size_t i = 0; i < small.size(); ++i) {
      const int f = more_fresh ? small[i] : big[i];
      const int o = more_fresh ? big[i] : small[i];
      cost += std::min(cap, std::abs(wrap(angle_of(obs[o].joint, palm) - (map_angle_[f] + turn))));
    }
    if (cost < best) best = cost, best_big.assign(big.begin(), big.begin() + small.size());
  } while (std::next_permutation(big.begin(), big.end()));
  if (pairs)
    for (size_t i = 0; i < small.size(); ++i)
      pairs->push_back(more_fresh ? std::pair{small[i], best_big[i]}
                                  : std::pair{best_big[i], small[i]});
  return best;
}

double FingerNumbering::map_cost(const std::vector<FingerObservation>& obs, const PalmCircle& palm,
                                 double turn) const {
  std::vector<int> fingers(kFingers), all(obs.size());
  std::iota(fingers.begin(), fingers.end(), 0);
  std::iota(all.begin(), all.end(), 0);
  return assignment(obs, fingers, all, palm, turn, nullptr, kOutlierRad);
}

double FingerNumbering::aligned_turn(const std::vector<FingerObservation>& obs,
                                     const PalmCircle& palm) const {
  // The turn that lays the observations' joints best onto the joint map: tried at every angle
  // that puts one observation on one mapped joint; among equally good ones, the smallest (with a
  // single finger every candidate fits, and the nearest mapped joint is the likeliest).
  std::vector<int> fingers(kFingers), fresh(obs.size());
  std::iota(fingers.begin(), fingers.end(), 0);
  std::iota(fresh.begin(), fresh.end(), 0);
  double best = 1e18, best_turn = 0;
  for (size_t o = 0; o < obs.size(); ++o)
    for (int f = 0; f < kFingers; ++f) {
      const double turn = wrap(angle_of(obs[o].joint, palm) - map_angle_[f]);
      const double cost = assignment(obs, fingers, fresh, palm, turn, nullptr, kOutlierRad) +
                          kTurnTieBreak * std::abs(turn);
      if (cost < best) best = cost, best_turn = turn;
    }
  return best_turn;
}

bool FingerNumbering::in_wrist_sector(const FingerObservation& o, const PalmCircle& palm,
                                      double turn) const {
  // The thumb's joint swings by tens of degrees with its abduction, so the sector is centred on
  // the wrist with a fixed width rather than reaching to the fingers at initialisation.
  const double reach = std::min(p_.wrist_sector_deg * CV_PI / 360, 0.8 * wrist_half_gap_);
  return reach > 0 && std::abs(wrap(angle_of(o.joint, palm) - (wrist_angle_ + turn))) < reach;
}

void FingerNumbering::track(const std::vector<FingerObservation>& obs, const PalmCircle& palm,
                            double fallback_turn, bool followed) {
  const int n = static_cast<int>(obs.size());
  std::array<int, kFingers> match;
  match.fill(-1);
  std::vector<char> used(n, 0);
  // Algorithms 5 and 6 only while centroid tracking follows the hand; otherwise every finger is
  // numbered by the joint map (below).
  for (int f = 0; f < kFingers && !followed; ++f) match[f] = -2;
  // Algorithm 5, nearest pairs first.
  struct Pair {
    double d;
    int f, o;
  };
  std::vector<Pair> pairs;
  for (int f = 0; f < kFingers; ++f) {
    if (!finger_[f].visible) continue;
    for (int o = 0; o < n; ++o) {
      const double d = cv::norm(obs[o].centroid - finger_[f].centroid);
      if (d < p_.track_px) pairs.push_back({d, f, o});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.d < y.d; });
  for (const Pair& pr : pairs)
    if (match[pr.f] == -1 && !used[pr.o]) match[pr.f] = pr.o, used[pr.o] = 1;
  // Algorithm 6: a finger whose last centroid is inside a cluster is still that cluster.
  for (int f = 0; f < kFingers; ++f) {
    if (!finger_[f].visible || match[f] != -1) continue;
    for (int o = 0; o < n; ++o)
      if (!used[o] && obs[o].outline.size() >= 3 &&
          cv::pointPolygonTest(obs[o].outline, finger_[f].centroid, false) >= 0) {
        match[f] = o, used[o] = 1;
        break;
      }
  }
  // A finger that reappeared less than `settle_frames` ago is still emerging (its joint, from
  // the PCA of a partial cluster, is unreliable): its number is decided again by the joint map.
  for (int f = 0; f < kFingers; ++f)
    if (match[f] >= 0 && age_[f] < p_.settle_frames) used[match[f]] = 0, match[f] = -1;
  // Reappearing fingers: the joint map, turned as the settled fingers' joints turned (when none
  // was found again, e.g. frames far apart, as the observations lie best on the map).
  const double turn = turn_known(match) ? turn_of(obs, match, palm) : fallback_turn;
  std::vector<int> hidden, fresh;
  for (int f = 0; f < kFingers; ++f)
    if (match[f] < 0) hidden.push_back(f);
  for (int o = 0; o < n; ++o)
    if (!used[o]) fresh.push_back(o);
  std::vector<std::pair<int, int>> pairs_found;
  assignment(obs, hidden, fresh, palm, turn, &pairs_found);
  for (const auto& [f, o] : pairs_found) match[f] = o;
  // Algorithm 7: numbers must follow the angle around the palm; sort them when they do not.
  std::vector<int> ids, os;
  for (int f = 0; f < kFingers; ++f)
    if (match[f] >= 0) ids.push_back(f), os.push_back(match[f]);
  // The angle is measured from the wrist, so that the order has no seam between the thumb and
  // the little finger.
  const auto from_wrist = [&](int o) {
    const double d = wrap(angle_of(obs[o].joint, palm) - (wrist_angle_ + turn)) * direction_;
    return d < 0 ? d + 2 * CV_PI : d;
  };
  std::sort(os.begin(), os.end(), [&](int x, int y) { return from_wrist(x) < from_wrist(y); });
  std::array<int, kFingers> was{};
  for (int f = 0; f < kFingers; ++f) was[f] = finger_[f].visible ? age_[f] : -1;
  for (int f = 0; f < kFingers; ++f) finger_[f].visible = false;
  for (size_t i = 0; i < ids.size(); ++i) finger_[ids[i]] = from_obs(obs[os[i]]);
  for (int f = 0; f < kFingers; ++f)
    age_[f] = !finger_[f].visible ? 0
              : was[f] < 0        ? 1
                                  : std::min(was[f] + elapsed_, p_.settle_frames);
}

void FingerNumbering::process(ProcessContext& ctx) {
  const double t = ctx.timestamp().media_time_s;
  elapsed_ = timed_ ? std::max(1, static_cast<int>(std::lround((t - last_time_s_) * p_.fps))) : 1;
  timed_ = true;
  last_time_s_ = t;
  const BaseJoints* joints = ctx.get<BaseJoints>("joints");
  const PalmCircle* palm = ctx.get<PalmCircle>("palm");
  if (!palm) {
    missing_ += elapsed_;
    if (missing_ > p_.lost_frames) forget();
    return;
  }
  missing_ = 0;
  const std::vector<FingerObservation> none;
  const std::vector<FingerObservation>& obs = joints ? joints->fingers : none;
  // Once the wrist is known, a cluster in its direction (the forearm at the segment's edge) is no
  // finger, and does not count towards the five of an initialisation.
  std::vector<FingerObservation> kept;
  double turn = 0;
  bool followed = true;  // false: the centroids' matches contradict the joint map
  if (initialised_) {
    // The turn from the settled fingers found again by centroid (Alg. 5 alone); when none is
    // (the hand moved further than track_px since the last frame), from how the observations lie
    // on the joint map, so that a stale wrist direction does not take a finger for the forearm.
    std::array<int, kFingers> near;
    near.fill(-1);
    for (int f = 0; f < kFingers; ++f)
      for (size_t o = 0; o < obs.size() && finger_[f].visible; ++o)
        if (cv::norm(obs[o].centroid - finger_[f].centroid) < p_.track_px) {
          near[f] = static_cast<int>(o);
          break;
        }
    // At the stream's frame rate the centroids are followed (the thesis' tracking; without a
    // settled finger found again the hand has not turned). Between frames further apart a hand
    // can turn further than track_px and a finger's centroid land near another's old one: there
    // the centroids' turn is followed unless it lays the observations badly onto the map (more
    // than kFollowRad a finger on average) and their own best fit lays them clearly better, and
    // with no settled finger found again the best fit is the turn. (A small mismatch is no
    // reason: two or three fingers fit some other turn with other numbers well.)
    const bool far_apart = elapsed_ > 1;
    const double aligned = far_apart ? aligned_turn(obs, *palm) : 0;
    turn = aligned;
    if (turn_known(near)) {
      const double by_centroids = turn_of(obs, near, *palm);
      const double cost = far_apart ? map_cost(obs, *palm, by_centroids) : 0;
      if (!far_apart || cost <= kFollowRad * static_cast<double>(obs.size()) ||
          cost <= map_cost(obs, *palm, aligned) + kTurnMargin)
        turn = by_centroids;
      else
        followed = false;
    }
    for (const FingerObservation& o : obs)
      if (!in_wrist_sector(o, *palm, turn)) kept.push_back(o);
  }
  const std::vector<FingerObservation>& fingers = initialised_ ? kept : obs;
  if (fingers.size() == kFingers &&
      widest_gap(fingers, *palm) >= p_.min_wrist_gap_deg * CV_PI / 180)
    initialise(fingers, *palm);
  else if (initialised_)
    track(fingers, *palm, turn, followed);
  NumberedFingers out;
  out.initialised = initialised_;
  out.palm = *palm;
  if (initialised_) {
    out.finger = finger_;
    if (p_.hide_settling)
      for (int f = 0; f < kFingers; ++f)
        if (age_[f] < p_.settle_frames) out.finger[f].visible = false;
  }
  ctx.emit("fingers", out);
}

HF_REGISTER_NODE(FingerNumbering)

}  // namespace hf::lack
