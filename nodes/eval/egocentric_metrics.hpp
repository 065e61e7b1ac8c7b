// The egocentric evaluation's scoring (nodes/eval/egocentric_eval.cpp), on frames collected
// from the graph (run_collect): which scripted swipes were recognised once in the right
// direction, which events were stray, and the screen-corner and fingertip errors. Apart from the
// runs so that it can be tested on hand-made frames of known errors.
#pragma once

#include <iosfwd>
#include <vector>

#include "nodes/eval/evaluator.hpp"

namespace hf::eval {

// The upper median (the element at n/2; NaN when empty), as this evaluation has always reported.
double upper_median(std::vector<double> v);

struct SwipeScore {
  int swipes = 0, correct = 0, stray_events = 0;
  double minutes = 0;  // the latest truth time seen, in minutes
};

// Scripted swipes are the frames sharing a gesture_index ("camera.truth" with a swipe_<dir>
// gesture); an event ("swipe.event") belongs to each swipe whose span, extended by 0.3 s for the
// recognition delay, holds its time. A swipe is correct with exactly one event, in its
// direction; an event in no span is stray (logged when `log` is given). Adds to `s`.
void score_swipes(const Collected& c, SwipeScore& s, std::ostream* log);

// Adds, per frame with a truth: the four corner errors of "roi.region" when the screen is visible,
// and the error of "tip.tip" against the true index tip on frames where that tip lies inside the
// visible screen with the hand present (tip_truth_frames counts those, tip_frames those with a
// tip).
void add_errors(const Collected& c, std::vector<double>& corner_err, std::vector<double>& tip_err,
                int& region_frames, int& tip_frames, int& tip_truth_frames);

}  // namespace hf::eval
