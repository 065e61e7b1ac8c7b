// `handflow eval graphs/ng2014_stereo_ar.yaml`: accuracy of the stereo AR system (Ng, Tan, Wong,
// 000_..., Sec. III-D, Sec. IV) on synthetic_stereo.
//
// The reference pose is the paper's own hand coordinate system built from the true 3D points:
// O = the true palm centre, X = the true middle fingertip, A = the true thumb tip, all mapped into
// the rectified left camera frame by the true rig's R1 (the frame eq. (2) reconstructs in). The
// true rig is rebuilt from the graph's camera parameters (baseline_mm, distortion), so a graph
// running on an estimated calibration is charged for its calibration error.
//
// The true palm centre is the paper's construction (Sec. III-C: the maximum of the distance
// transform, i.e. the centre of the largest circle inscribed in the palm) applied to the true
// palm: the palm capsules of the hand model (the five metacarpal rays and the thenar) in the
// palm plane, where their inscribed circle is centred, taken to the palm surface facing the
// camera along the line of sight (what the disparity of that pixel measures). The synthetic
// hand-frame origin (`GroundTruth::palm_center3d`) lies 8 mm closer to the fingers than that
// centre (about 13 px at 300 mm): it is a different anatomical point, not the palm centre of the
// paper, and is reported separately (palm_to_model_origin_mm.median) for reference.
// Metrics (frames where the hand is present and a pose was produced):
//   pose_translation_error_mm.median   |t - O|
//   pose_rotation_error_deg.median     angle of R_true^T R
//   palm_middle_distance_error_mm.median  | |X - O|_estimated - |X - O|_true |
//   cube_reprojection_error_px.median  mean distance of the 8 drawn cube corners to the true cube's
//                                      projection with P1
//   palm_to_model_origin_mm.median     |t - palm_center3d| (reported only)
//   detection_rate.palm_pose           frames with a pose / frames with a hand (the accuracy
//                                      figures above are over the detected frames only)
//   false_hand_rate.no_hand / .distractors  frames with a pose / frames (no hand in the scene)
//   detection_rate.seed_N, cube_reprojection_error_px.seed_N (N = 1..6), and .pooled: palm_pose
//                                      in every scene (camera.seed: skin tones, rooms, lighting,
//                                      skin-coloured furniture), the same parameters (quick: 60
//                                      frames each); pose_translation_error_mm.seed_N reported
// Diagnostics: with the environment variable HF_NG2014_DUMP=FILE the palm_pose frames with a pose
// are written to FILE as CSV: the pose errors (translation components dx dy dz in mm), the 2D
// errors of the palm centre, middle tip and thumb tip in both rectified views (px, against the
// true points projected with P1/P2), the disparity errors of the three points (px), and the cube
// error split in two (cube_px_rot: the estimated rotation on the true origin; cube_px_origin: the
// true rotation on the estimated origin) and the rotation error's components about the hand's
// axes (rot_x/y/z_deg, see Ng2014Errors), so one can see which feature drives the errors. The
// graph needs the nodes features_left, features_right and points then.
#include "nodes/eval/ng2014_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <ostream>

#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "nodes/ar/hand_pose.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/hand_model.hpp"
#include "nodes/synth/raster.hpp"
#include "nodes/synth/stereo_rig.hpp"

namespace hf::eval {

namespace {

// The camera node's value of `param` in the graph file after the user's --set, or `def`.
double camera_param(const EvalOptions& opts, const std::string& param, double def) {
  GraphConfig g = load_graph_file(opts.graph.graph);
  for (const auto& s : opts.graph.sets) apply_set(g, s);
  for (const auto& n : g.nodes) {
    if (n.type != "synthetic_stereo") continue;
    double v = def;
    for (const auto& [k, src] : n.params)
      if (k == param) v = std::stod(src.text);
    return v;
  }
  return def;
}

cv::Vec3d to_rect(const cv::Matx33d& R1, const cv::Point3d& p) {
  return R1 * cv::Vec3d(p);
}

double segment_distance(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d ab = b - a;
  const double len2 = ab.dot(ab);
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return cv::norm(p - (a + s * ab));
}

}  // namespace

cv::Point3d palm_centre_model(const synth::HandModel& model) {
  // The palm capsules at the identity pose are in model coordinates; their outline in the palm
  // plane (z dropped) is the palm's silhouette seen face-on.
  synth::HandPose identity;
  identity.t = {0, 0, 0};
  std::vector<std::pair<cv::Point2d, cv::Point2d>> seg;
  std::vector<double> rad;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const synth::Capsule& c : model.capsules(synth::open_hand(), identity, 1.0, false)) {
    if (c.label != synth::kLabelPalm) continue;
    seg.push_back({{c.a[0], c.a[1]}, {c.b[0], c.b[1]}});
    rad.push_back(c.r);
    x0 = std::min({x0, c.a[0] - c.r, c.b[0] - c.r});
    x1 = std::max({x1, c.a[0] + c.r, c.b[0] + c.r});
    y0 = std::min({y0, c.a[1] - c.r, c.b[1] - c.r});
    y1 = std::max({y1, c.a[1] + c.r, c.b[1] + c.r});
  }
  constexpr double kStep = 0.1;  // mm per grid cell
  const int w = static_cast<int>(std::ceil((x1 - x0) / kStep)) + 3;
  const int h = static_cast<int>(std::ceil((y1 - y0) / kStep)) + 3;
  cv::Mat inside = cv::Mat::zeros(h, w, CV_8UC1);
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const cv::Point2d p(x0 + (u - 1) * kStep, y0 + (v - 1) * kStep);
      for (size_t k = 0; k < seg.size(); ++k)
        if (segment_distance(p, seg[k].first, seg[k].second) <= rad[k]) {
          inside.at<uint8_t>(v, u) = 255;
          break;
        }
    }
  cv::Mat dist;
  cv::distanceTransform(inside, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double max_v = 0;
  cv::minMaxLoc(dist, nullptr, &max_v);
  const cv::Moments mo = cv::moments(dist >= static_cast<float>(max_v) - 1.0f, true);
  return {x0 + (mo.m10 / mo.m00 - 1) * kStep, y0 + (mo.m01 / mo.m00 - 1) * kStep, 0.0};
}

cv::Point3d true_palm_centre(const synth::GroundTruth& truth) {
  static const synth::HandModel model;
  static const cv::Point3d centre = palm_centre_model(model);
  const cv::Vec3d c =
      truth.pose.R * (cv::Vec3d(centre.x, centre.y, centre.z) * truth.hand_scale) + truth.pose.t;
  // Along the line of sight to the palm surface facing the camera (the palm capsules only: a
  // finger in front of the palm does not move its centre).
  const cv::Vec3d d(c[0] / c[2], c[1] / c[2], 1);
  double best = std::numeric_limits<double>::infinity();
  for (const synth::Capsule& k :
       model.capsules(truth.angles, truth.pose, truth.hand_scale, false)) {
    if (k.label != synth::kLabelPalm) continue;
    double s;
    cv::Vec3d n;
    if (synth::intersect(synth::Primitive::capsule(k.a, k.b, k.r, k.label, 0), {0, 0, 0}, d, s, n))
      best = std::min(best, s);
  }
  if (!std::isfinite(best)) return {c[0], c[1], c[2]};
  return {d[0] * best, d[1] * best, best};
}

namespace {}  // namespace

Ng2014Errors ng2014_frame_errors(const HandFramePose& pose, const synth::GroundTruth& truth,
                                 const cv::Matx33d& R1, const cv::Matx34d& P1, double cube_mm) {
  Ng2014Errors e;
  const cv::Vec3d O = to_rect(R1, true_palm_centre(truth));
  const cv::Vec3d X = to_rect(R1, truth.fingers[2].joints3d[3]);
  const cv::Vec3d A = to_rect(R1, truth.fingers[0].joints3d[3]);
  e.O = O;
  e.X = X;
  e.A = A;
  cv::Matx33d R_true;
  if (!nodes::hand_axes(O, X, A, R_true)) return e;
  e.valid = true;
  e.translation_mm = cv::norm(pose.t - O);
  const cv::Matx33d d = R_true.t() * pose.R;
  const double c = std::clamp((cv::trace(d) - 1) / 2, -1.0, 1.0);
  e.rotation_deg = std::acos(c) * 180 / CV_PI;
  cv::Vec3d rv;
  cv::Rodrigues(d, rv);
  e.rotation_vec_deg = rv * (180 / CV_PI);
  e.palm_middle_mm = std::abs(pose.palm_middle_mm - cv::norm(X - O));
  const auto corners = nodes::cube_corners(cube_mm);
  double sum = 0, rot = 0, origin = 0;
  for (int i = 0; i < 8; ++i) {
    const cv::Point2d truth_px = nodes::project(P1, R_true * corners[i] + O);
    sum += cv::norm(pose.cube2d[i] - truth_px);
    rot += cv::norm(nodes::project(P1, pose.R * corners[i] + O) - truth_px);
    origin += cv::norm(nodes::project(P1, R_true * corners[i] + pose.t) - truth_px);
  }
  e.cube_px = sum / 8;
  e.cube_px_rot = rot / 8;
  e.cube_px_origin = origin / 8;
  e.model_origin_mm = cv::norm(pose.t - to_rect(R1, truth.palm_center3d));
  return e;
}

namespace {

using Frame = Collected::value_type;

constexpr int kSceneSeeds = 6;  // synthetic_stereo's scene seeds the evaluation covers

// The per-frame errors of the palm_pose frames with a hand and a pose.
struct PoseErrors {
  std::vector<double> t, r, d, c, o;  // translation, rotation, palm-middle, cube, model origin
  int present = 0, found = 0;         // frames with a hand; of them, frames with a pose
  double detection_rate() const { return present ? static_cast<double>(found) / present : 0.0; }
};

void collect_pose_errors(
    const Collected& frames, const cv::Matx33d& R1, const cv::Matx34d& P1, PoseErrors& pe,
    const std::function<void(const Frame&, const synth::GroundTruth&, const HandFramePose&,
                             const Ng2014Errors&)>& per_frame) {
  for (const auto& f : frames) {
    const auto t = f.find("camera.truth");
    if (t == f.end() || !t->second.holds<synth::GroundTruth>()) continue;
    const auto& truth = t->second.get<synth::GroundTruth>();
    if (!truth.hand_present) continue;
    ++pe.present;
    const auto p = f.find("pose.pose");
    if (p == f.end() || !p->second.holds<HandFramePose>()) continue;
    ++pe.found;
    const auto& pose = p->second.get<HandFramePose>();
    const Ng2014Errors e = ng2014_frame_errors(pose, truth, R1, P1, 50);
    if (!e.valid) continue;
    pe.t.push_back(e.translation_mm);
    pe.r.push_back(e.rotation_deg);
    pe.d.push_back(e.palm_middle_mm);
    pe.c.push_back(e.cube_px);
    pe.o.push_back(e.model_origin_mm);
    if (per_frame) per_frame(f, truth, pose, e);
  }
}

}  // namespace

Metrics ng2014_evaluate(const EvalOptions& opts) {
  std::ostream* log = opts.log;
  const synth::StereoRig rig = synth::make_stereo_rig(camera_param(opts, "baseline_mm", 60),
                                                      camera_param(opts, "distortion", 1));
  cv::Mat r1, p1;
  rig.R1.convertTo(r1, CV_64F);
  rig.P1.convertTo(p1, CV_64F);
  const cv::Matx33d R1(r1.ptr<double>());
  const cv::Matx34d P1(p1.ptr<double>());
  const int64_t pose_frames = opts.quick ? 150 : -1;
  const int64_t empty_frames = opts.quick ? 30 : -1;

  // HF_NG2014_DUMP=FILE: one CSV line per palm_pose frame with a pose (diagnostics: which of
  // the palm centre, the fingertips, depth or rotation drives the errors). Needs the graph's
  // features_left/features_right nodes.
  const char* dump_path = std::getenv("HF_NG2014_DUMP");
  std::ofstream dump;
  cv::Matx34d P2;
  if (dump_path && *dump_path) {
    dump.open(dump_path);
    if (!dump) throw RuntimeError(std::string("HF_NG2014_DUMP: cannot write ") + dump_path);
    cv::Mat p2;
    rig.P2.convertTo(p2, CV_64F);
    P2 = cv::Matx34d(p2.ptr<double>());
    dump << "frame,z_true,t_err,dx,dy,dz,rot_deg,palm_middle,cube_px,"
            "palmL_dx,palmL_dy,palmR_dx,palmR_dy,midL_dx,midL_dy,midR_dx,midR_dy,"
            "thL_dx,thL_dy,thR_dx,thR_dy,disp_palm_err,disp_mid_err,disp_th_err,cube_px_rot,"
            "cube_px_origin,rot_x_deg,rot_y_deg,rot_z_deg\n";
  }

  Metrics m;
  PoseErrors pe;
  {
    if (log) *log << "ng2014: palm_pose\n";
    std::vector<std::string> ports{"camera.truth", "pose.pose"};
    if (dump.is_open())
      for (const char* q : {"features_left.features", "features_right.features", "points.points"})
        ports.push_back(q);
    const Collected c = run_collect(opts, {"camera.sequence=palm_pose"}, ports, pose_frames);
    collect_pose_errors(
        c, R1, P1, pe,
        [&](const Frame& f, const synth::GroundTruth& truth, const HandFramePose& pose,
            const Ng2014Errors& e) {
          if (!dump.is_open()) return;
          const auto fl = f.find("features_left.features"), fr = f.find("features_right.features");
          const auto pp = f.find("points.points");
          if (fl == f.end() || fr == f.end() || pp == f.end()) return;
          const auto& L = fl->second.get<HandFeatures2D>();
          const auto& Rv = fr->second.get<HandFeatures2D>();
          const auto& P3 = pp->second.get<HandFeatures3D>();
          const cv::Vec3d &O = e.O, &X = e.X, &A = e.A;
          const auto err = [&](const cv::Point2f& got, const cv::Matx34d& P, const cv::Vec3d& X3) {
            return cv::Point2d(got) - nodes::project(P, X3);
          };
          const cv::Point2d el[3] = {err(L.palm, P1, O), err(L.tips[L.middle], P1, X),
                                     err(L.tips[L.thumb], P1, A)};
          const cv::Point2d erv[3] = {err(Rv.palm, P2, O), err(Rv.tips[Rv.middle], P2, X),
                                      err(Rv.tips[Rv.thumb], P2, A)};
          const cv::Vec3d T3[3] = {O, X, A};
          const double dgot[3] = {P3.disparity_palm, P3.disparity_middle, P3.disparity_thumb};
          dump << truth.frame << ',' << O[2] << ',' << e.translation_mm << ',' << pose.t[0] - O[0]
               << ',' << pose.t[1] - O[1] << ',' << pose.t[2] - O[2] << ',' << e.rotation_deg << ','
               << e.palm_middle_mm << ',' << e.cube_px;
          for (int i = 0; i < 3; ++i)
            dump << ',' << el[i].x << ',' << el[i].y << ',' << erv[i].x << ',' << erv[i].y;
          for (int i = 0; i < 3; ++i) {
            const double dtrue = nodes::project(P1, T3[i]).x - nodes::project(P2, T3[i]).x;
            dump << ',' << dgot[i] - dtrue;
          }
          dump << ',' << e.cube_px_rot << ',' << e.cube_px_origin;
          for (int i = 0; i < 3; ++i) dump << ',' << e.rotation_vec_deg[i];
          dump << '\n';
        });
  }
  const std::string n = std::to_string(pe.t.size()) + " frames with a pose";
  m["pose_translation_error_mm.median"] = {median(pe.t), "<= 5", n};
  m["pose_rotation_error_deg.median"] = {median(pe.r), "<= 3", n};
  m["palm_middle_distance_error_mm.median"] = {median(pe.d), "<= 5", "paper: 10 cm checked by eye"};
  m["cube_reprojection_error_px.median"] = {median(pe.c), "<= 3", n};
  m["palm_to_model_origin_mm.median"] = {median(pe.o), "", "|t - palm_center3d|, reported only"};
  m["detection_rate.palm_pose"] = {pe.detection_rate(), ">= 0.9",
                                   std::to_string(pe.present) + " frames with a hand"};
  // Every scene: seeds 1-6 (skin tones, rooms, lighting, skin-coloured furniture), one parameter
  // set. The detection rate carries its target beside the accuracy over the detected frames.
  {
    PoseErrors pooled;
    for (int seed = 1; seed <= kSceneSeeds; ++seed) {
      const std::string tag = ".seed_" + std::to_string(seed);
      if (log) *log << "ng2014: palm_pose, camera.seed=" << seed << "\n";
      const Collected c =
          run_collect(opts, {"camera.sequence=palm_pose", "camera.seed=" + std::to_string(seed)},
                      {"camera.truth", "pose.pose"}, opts.quick ? 60 : pose_frames);
      PoseErrors ps;
      collect_pose_errors(c, R1, P1, ps, nullptr);
      m["detection_rate" + tag] = {
          ps.detection_rate(), ">= 0.9",
          std::to_string(ps.found) + "/" + std::to_string(ps.present) + " frames with a hand"};
      m["cube_reprojection_error_px" + tag] = {
          median(ps.c), "<= 3", std::to_string(ps.c.size()) + " frames with a pose (median)"};
      m["pose_translation_error_mm" + tag] = {median(ps.t), "", "median, reported only"};
      for (std::vector<double> PoseErrors::*v :
           {&PoseErrors::t, &PoseErrors::r, &PoseErrors::d, &PoseErrors::c, &PoseErrors::o})
        (pooled.*v).insert((pooled.*v).end(), (ps.*v).begin(), (ps.*v).end());
      pooled.present += ps.present;
      pooled.found += ps.found;
    }
    m["detection_rate.pooled"] = {
        pooled.detection_rate(), ">= 0.9",
        std::to_string(pooled.found) + "/" + std::to_string(pooled.present) + " frames, seeds 1-6"};
    m["cube_reprojection_error_px.pooled"] = {
        median(pooled.c), "<= 3", std::to_string(pooled.c.size()) + " frames with a pose"};
  }
  for (const std::string seq : {"no_hand", "distractors"}) {
    if (log) *log << "ng2014: " << seq << "\n";
    const Collected c = run_collect(opts, {"camera.sequence=" + seq}, {"pose.pose"}, empty_frames);
    int hands = 0;
    for (const auto& f : c) {
      const auto p = f.find("pose.pose");
      if (p != f.end() && p->second.holds<HandFramePose>()) ++hands;
    }
    m["false_hand_rate." + seq] = {c.empty() ? 0.0 : static_cast<double>(hands) / c.size(), "== 0",
                                   std::to_string(c.size()) + " frames"};
  }
  return m;
}

HF_REGISTER_EVALUATOR("ng2014_stereo_ar",
                      "Ng, Tan, Wong stereo AR: hand pose, palm-middle distance, cube "
                      "reprojection on palm_pose; false hands on no_hand and distractors",
                      ng2014_evaluate)

}  // namespace hf::eval
