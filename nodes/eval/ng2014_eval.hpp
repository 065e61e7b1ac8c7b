// The evaluation of graphs/ng2014_stereo_ar.yaml (see ng2014_eval.cpp for the protocol).
#pragma once

#include <opencv2/core.hpp>

#include "nodes/eval/evaluator.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/synth/ground_truth.hpp"
#include "nodes/synth/hand_model.hpp"

namespace hf::eval {

struct Ng2014Errors {
  bool valid = false;
  double translation_mm = 0, rotation_deg = 0, palm_middle_mm = 0, cube_px = 0;
  // cube_px split in two: the estimated rotation on the true origin, the true rotation on the
  // estimated origin (diagnostics: which of the two drives the cube error).
  double cube_px_rot = 0, cube_px_origin = 0;
  // The rotation error R_true^T R as a rotation vector in the true hand frame (degrees): x about
  // the palm-to-middle-tip axis (roll: the thumb's side), y about the palm's across axis (pitch:
  // the tips' depth against the palm's), z about the palm normal (in the image plane).
  cv::Vec3d rotation_vec_deg;
  double model_origin_mm = 0;  // |t - palm_center3d| (the synthetic hand-frame origin)
  // The true points measured against (rectified left camera frame, mm): palm centre O, middle
  // fingertip X, thumb tip A.
  cv::Vec3d O, X, A;
};

// The palm centre of the hand model in model coordinates (mm, palm plane z = 0): the centre of the
// largest circle inscribed in the palm capsules' face-on outline (the paper's distance-transform
// maximum applied to the true palm).
cv::Point3d palm_centre_model(const synth::HandModel& model);
// That centre for the posed hand of `truth`, on the palm surface facing the camera along the line
// of sight (left camera frame, mm).
cv::Point3d true_palm_centre(const synth::GroundTruth& truth);
// One frame's errors against the paper's hand frame built from the true points (rectified frame).
Ng2014Errors ng2014_frame_errors(const HandFramePose& pose, const synth::GroundTruth& truth,
                                 const cv::Matx33d& R1, const cv::Matx34d& P1, double cube_mm);
Metrics ng2014_evaluate(const EvalOptions& opts);

}  // namespace hf::eval
