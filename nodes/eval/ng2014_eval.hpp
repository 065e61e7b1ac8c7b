// The evaluation of graphs/ng2014_stereo_ar.yaml (see ng2014_eval.cpp for the protocol).
#pragma once

#include <opencv2/core.hpp>

#include "nodes/eval/evaluator.hpp"
#include "nodes/stereo/stereo_types.hpp"
#include "nodes/synth/ground_truth.hpp"

namespace hf::eval {

struct Ng2014Errors {
  bool valid = false;
  double translation_mm = 0, rotation_deg = 0, palm_middle_mm = 0, cube_px = 0;
};

// One frame's errors against the paper's hand frame built from the true points (rectified frame).
Ng2014Errors ng2014_frame_errors(const HandFramePose& pose, const synth::GroundTruth& truth,
                                 const cv::Matx33d& R1, const cv::Matx34d& P1, double cube_mm);
Metrics ng2014_evaluate(const EvalOptions& opts);

}  // namespace hf::eval
