#include "nodes/joints/lack_depth_angles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/joints/depth_geometry.hpp"

namespace hf::lack {

NodeSpec DepthAngles::spec() {
  return SpecBuilder<DepthAngles>("lack_depth_angles", "joints")
      .summary(
          "Finger flexion fitted to the depth of each finger's pixels (finger model on the palm "
          "plane); abduction, thumb and hidden fingers by Algorithms 8-10; median filter.")
      .reference("Lack 2014, Sec. 3.5 (Algorithms 8-10 replaced for the flexion)")
      .input<NumberedFingers>("fingers", "numbered fingers with the palm")
      .optional_input<FingerClusters>("clusters",
                                      "the pixels of each finger (matched by the fingertip)")
      .optional_input<cv::Mat>("depth", "16UC1 depth in mm (without it: Algorithms 8-10)",
                               {"16UC1"})
      .output<hf::synth::HandAngles>("angles",
                                     "joint angles (degrees) for hand_model_render; the last "
                                     "estimate (at first the open hand) while there is no hand")
      .output<HandPoseEstimate>("estimate", "palm, fingers, 3D points and angles of the frame")
      .param(&Params::depth_fit, "depth_fit",
             "fit the flexion to the depth (false: Algorithms 8-10 alone, as lack_joint_angles)")
      .param(&Params::focal_px, "focal_px", "focal length (px)", 1, 10000)
      .param(&Params::cx, "cx", "principal point x (px)", -10000, 10000)
      .param(&Params::cy, "cy", "principal point y (px)", -10000, 10000)
      .param(&Params::thumb_rest_deg, "thumb_rest_deg",
             "the thumb's rest direction in the palm plane, degrees from the hand's distal axis "
             "towards the thumb (the synthetic hand's: 39.2)",
             -180, 180)
      .param(&Params::middle_factor, "middle_factor",
             "coupled search: theta3 = this x theta2 (thesis: 0.9)", 0, 2)
      .param(&Params::top_factor, "top_factor", "theta4 = this x theta3", 0, 2)
      .param(&Params::fit_middle, "fit_middle",
             "fit theta3 independently of theta2 (false: the coupling alone)")
      .param(&Params::palm_facing_camera, "palm_facing_camera",
             "flexion bends towards the camera (false: away, the back of the hand seen)")
      .param(&Params::palm_half_thickness_mm, "palm_half_thickness_mm",
             "seen palm surface to the mid-plane of the base joints (mm)", 0, 100)
      .param(&Params::offset_search_mm, "offset_search_mm",
             "searched shift of the base joint along the finger (mm)", 0, 50)
      .param(&Params::min_points, "min_points",
             "fewer depth pixels on a finger: Algorithms 8-10 for it", 3, 100000)
      .param(&Params::max_points, "max_points", "pixels per finger used by the fit (subsampled)",
             10, 100000)
      .param(&Params::match_px, "match_px",
             "a cluster belongs to a numbered finger when their tips are this close (px)", 0, 1000)
      .param(&Params::hidden_from_depth, "hidden_from_depth",
             "fit hidden fingers to the depth along their last seen line (false: Alg. 9/10)")
      .param(&Params::corridor_mm, "corridor_mm",
             "hidden finger: pixels this close to its line in the palm plane (mm)", 1, 100)
      .param(&Params::raised_mm, "raised_mm",
             "hidden finger: inside the palm circle, pixels this far in front of the palm (mm)", 0,
             100)
      .param(&Params::fit_top, "fit_top",
             "fit theta4 as well (false: theta4 = top_factor x theta3)")
      .param(&Params::max_rms_mm, "max_rms_mm",
             "a fit whose rms point distance is larger is rejected (Algorithms 8-10 instead)", 0,
             100)
      .param(&Params::free_space_weight, "free_space_weight",
             "weight of the model surface lying in front of the seen depth (0 = off)", 0, 1000)
      .param(&Params::median_window, "median_window", "median over this many frames (1 = off)", 1,
             99)
      .param(&Params::coupling_weight, "coupling_weight",
             "prior towards the coupling: + this x (theta3 - middle_factor x theta2)^2 in the cost",
             0, 1000)
      .param(&Params::remember_extension, "remember_extension",
             "a hidden finger's line is remembered from frames where its joint -> tip reaches "
             "this x the model finger's length (0 = every frame)",
             0, 1.5)
      .param(&Params::palm_behind_mm, "palm_behind_mm",
             "the palm plane restarts from the disc pixels lying more than this behind it while "
             "they are >= 15 % of the disc (fingers folded over the palm); 0 = off",
             0, 100)
      .param(&Params::dense_search, "dense_search",
             "dense grid search (5-8x slower; the reference of the default coarse grids + "
             "compass search)")
      .param(&Params::phalanx_mm, "phalanx_mm",
             "finger model: phalanx lengths (mm), proximal/middle/distal for thumb, index, middle, "
             "ring, little (thumb's third 0); default: the synthetic hand's",
             0, 300)
      .param(&Params::phalanx_radius_mm, "phalanx_radius_mm",
             "finger model: phalanx radii (mm), in phalanx_mm's order", 0, 100)
      .param(&Params::base_joint_mm, "base_joint_mm",
             "finger model: x, y, z of each finger's base joint in the hand frame (mm, palm "
             "mid-plane, +y to the fingers, +x to the thumb)",
             -300, 300)
      .param(&Params::rest_splay_deg, "rest_splay_deg",
             "finger model: each finger's rest direction in the palm plane (degrees towards +x)",
             -90, 90)
      .example(
          "- id: angles\n  type: lack_depth_angles\n  inputs: { fingers: kalman.fingers, "
          "clusters: clusters.clusters, depth: camera.depth }")
      .check([](const Params& p) {
        return rules::not_above("min_points", p.min_points, "max_points", p.max_points);
      })
      .check([](const Params& p) { return finger_lists_issue(finger_lists(p)); })
      .build();
}

void DepthAngles::corridor(const cv::Mat& depth, const PalmCircle& palm, const Plane3& seen,
                           const Plane3& mid, int f, std::vector<cv::Vec3d>& out) const {
  out.clear();
  const double zp = palm.depth_mm;
  const double k = p_.focal_px / zp;  // px per mm at the palm
  const cv::Point2f dir = seen_[f].dir, perp(-dir.y, dir.x);
  const cv::Point2f j = palm.center + seen_[f].offset_mm * static_cast<float>(k);
  const double t0 = -15 * k, t1 = 100 * k, lw = (p_.corridor_mm + 6) * k;
  cv::Rect box;
  for (double t : {t0, t1})
    for (double l : {-lw, lw}) {
      const cv::Point2f c = j + dir * static_cast<float>(t) + perp * static_cast<float>(l);
      const cv::Rect r(cvFloor(c.x), cvFloor(c.y), 2, 2);
      box = box.area() ? (box | r) : r;
    }
  box &= cv::Rect(0, 0, depth.cols, depth.rows);
  const cv::Vec3d j3 = ray_on_plane(j, mid, p_);
  const cv::Vec3d axis = plane_direction(j, dir, mid, p_);
  const double r2 = static_cast<double>(palm.radius) * palm.radius;
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) {
      const uint16_t d = depth.at<uint16_t>(y, x);
      if (d == 0 || d < zp - 200 || d > zp + 40) continue;  // holes, background
      const cv::Point2f q = cv::Point2f(static_cast<float>(x), static_cast<float>(y)) - j;
      const double t = q.dot(dir), l = q.dot(perp);
      if (t < t0 || t > t1 || std::abs(l) > lw) continue;
      const cv::Vec3d P = back_project(x, y, d, p_);
      cv::Vec3d r = P - j3;
      r -= mid.normal * r.dot(mid.normal);
      r -= axis * r.dot(axis);
      if (cv::norm(r) > p_.corridor_mm) continue;
      const double raised = (P - seen.point).dot(seen.normal);
      const double dx = x - palm.center.x, dy = y - palm.center.y;
      if (raised < p_.raised_mm && dx * dx + dy * dy <= r2) continue;  // the palm itself
      out.push_back(P);
    }
}

void DepthAngles::process(ProcessContext& ctx) {
  const NumberedFingers* nf = ctx.get<NumberedFingers>("fingers");
  if (!nf || !nf->initialised) {
    history_.clear();
    ctx.emit("angles", held_);
    return;
  }
  JointAnglesParams jp;
  jp.focal_px = p_.focal_px;
  jp.cx = p_.cx;
  jp.cy = p_.cy;
  jp.thumb_rest_deg = p_.thumb_rest_deg;
  jp.middle_factor = p_.middle_factor;
  jp.top_factor = p_.top_factor;
  jp.phalanx_mm = p_.phalanx_mm;
  jp.base_joint_mm = p_.base_joint_mm;
  jp.rest_splay_deg = p_.rest_splay_deg;
  HandPoseEstimate e = estimate_pose(*nf, jp, frame_);

  const cv::Mat* depth = ctx.get<cv::Mat>("depth");
  const FingerClusters* cl = ctx.get<FingerClusters>("clusters");
  if (p_.depth_fit && depth && !depth->empty()) {
    check_mat(*depth, CV_16UC1, "lack_depth_angles input 'depth'");
    const PalmCircle& palm = nf->palm;
    const double zp = palm.depth_mm;
    // The palm plane from the depth pixels of the palm disc (inner 80 %).
    std::vector<cv::Vec3d> disc;
    const int r = static_cast<int>(palm.radius * 0.8f);
    const int cxp = cvRound(palm.center.x), cyp = cvRound(palm.center.y);
    for (int y = std::max(0, cyp - r); y <= std::min(depth->rows - 1, cyp + r); y += 2)
      for (int x = std::max(0, cxp - r); x <= std::min(depth->cols - 1, cxp + r); x += 2) {
        if ((x - cxp) * (x - cxp) + (y - cyp) * (y - cyp) > r * r) continue;
        const uint16_t d = depth->at<uint16_t>(y, x);
        if (d == 0 || std::abs(d - zp) > 40) continue;
        disc.push_back(back_project(x, y, d, p_));
      }
    const std::optional<Plane3> seen = fit_palm_plane(disc, p_.palm_behind_mm);
    if (seen && zp > 0) {
      Plane3 mid;
      const cv::Vec3d surface_centre = ray_on_plane(palm.center, *seen, p_);
      mid.point = surface_centre - seen->normal * p_.palm_half_thickness_mm;
      mid.normal = p_.palm_facing_camera ? seen->normal : -seen->normal;
      std::vector<bool> used(cl ? cl->clusters.size() : 0, false);
      std::vector<cv::Vec3d> pts;
      for (int f = 1; f < kFingers; ++f) {
        const NumberedFinger& g = nf->finger[f];
        if (!g.visible) {
          if (p_.hidden_from_depth && seen_[f].valid) {
            corridor(*depth, palm, *seen, mid, f, pts);
            const cv::Vec3d axis = plane_direction(
                palm.center + seen_[f].offset_mm * static_cast<float>(p_.focal_px / zp),
                seen_[f].dir, mid, p_);
            if (const auto a = fit_finger_flexion(f, pts, mid, p_, &axis, depth)) {
              e.angles.finger[f].base = a->base;
              e.angles.finger[f].middle = a->middle;
              e.angles.finger[f].top = a->top;
            }
          }
          continue;
        }
        const cv::Point2f dir = g.tip - g.joint;
        const float dn = std::hypot(dir.x, dir.y);
        // The line a hidden finger is searched along later: kept from a finger seen extended
        // (joint -> tip at least remember_extension x the model finger's length, at the palm's
        // depth); a bending finger's short, foreshortened chord points elsewhere (the first line
        // seen is kept until then).
        const double full_mm = dims_.length[f][0] + dims_.length[f][1] + dims_.length[f][2];
        if (dn > 1 &&
            (!seen_[f].valid || dn * zp / p_.focal_px >= p_.remember_extension * full_mm)) {
          seen_[f].valid = true;
          seen_[f].offset_mm = (g.joint - palm.center) * static_cast<float>(zp / p_.focal_px);
          seen_[f].dir = dir / dn;
        }
        int best = -1;
        double bd = p_.match_px;
        for (size_t i = 0; cl && i < cl->clusters.size(); ++i) {
          const double d = cv::norm(cl->clusters[i].tip - g.tip);
          if (!used[i] && d <= bd) bd = d, best = static_cast<int>(i);
        }
        if (best < 0) continue;
        used[best] = true;
        pts.clear();
        for (const cv::Point& px : cl->clusters[best].points) {
          if (px.x < 0 || px.y < 0 || px.x >= depth->cols || px.y >= depth->rows) continue;
          const uint16_t d = depth->at<uint16_t>(px.y, px.x);
          if (d == 0 || d < zp - 200 || d > zp + 40) continue;  // holes, background
          pts.push_back(back_project(px.x, px.y, d, p_));
        }
        if (const auto a = fit_finger_flexion(f, pts, mid, p_, nullptr, depth)) {
          e.angles.finger[f].base = a->base;
          e.angles.finger[f].middle = a->middle;
          e.angles.finger[f].top = a->top;
        }
      }
    }
  }

  median_filter(history_, p_.median_window, e.angles);
  held_ = e.angles;
  ctx.emit("angles", e.angles);
  ctx.emit("estimate", std::move(e));
}

HF_REGISTER_NODE(DepthAngles)

}  // namespace hf::lack
