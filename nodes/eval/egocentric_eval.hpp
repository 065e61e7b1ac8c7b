// The evaluation of graphs/egocentric_swipe.yaml (002_..., the ESP32 first-person system):
// `handflow eval graphs/egocentric_swipe.yaml [--quick] [--json FILE]`.
//
// Synthetic (the graph as given, sequence set per run):
//   swipe_accuracy: over swipe_left/right/up/down, the scripted swipes (frames sharing one
//     gesture_index) with exactly one event between their start and 0.3 s after their end, in
//     the right direction; swipe_false_alarms.swipes counts events outside every swipe;
//   swipe_false_alarms.hover / .wander: events per minute on those sequences;
//   screen_corner_error_px.median: the region (roi.region) against the display corners, every
//     corner of every frame with a region; fingertip_error_px.median: tip.tip against the true
//     index fingertip on frames where both exist.
// Real (graphs/<name>_real.yaml next to the graph: video_source, no screen chain, the whole image
// is the region; ../shared/data/hands/ README):
//   fingertip_error_px.ti1k_median and .ti1k_within_20px over every image in ti1k/labels.txt
//   (tip_raw.tip: still images are not a track), .ti1k_clips_median over the labelled frames of
//   the clips (ti1k/clips/*.mp4, each run as a video), and the split by recording (ti1k_tuning):
//   .ti1k_median_tuning (images 1-60 and the translation clip: where the real graph's
//   parameters are chosen) and .ti1k_median_heldout (images 61-120, the rotation and scale
//   clips); swipe_accuracy.egogestar (videos
//   testvideo_{left,right,up,down}_*: exactly one event, the labelled one) and
//   swipe_false_alarm_rate.egogestar (the other videos with any event), on all videos and split
//   into _tuning (swipe videos *_1 and *_2, and every other non-swipe video in name order: the
//   set on which swipe parameters of the real graphs may be chosen) and _heldout (the rest).
//   The videos run graphs/<name>_real_video.yaml when it exists (a tracking video chain), else
//   graphs/<name>_real.yaml.
// Node ids used: camera, roi, tip, tip_raw, swipe.
#pragma once

#include <string>

namespace hf::eval {

// The real-data variant of a graph file: "x/egocentric_swipe.yaml" ->
// "x/egocentric_swipe_real.yaml".
std::string real_graph_path(const std::string& graph);

// The graph the EgoGestAR videos run: "x/a_real.yaml" -> "x/a_real_video.yaml" when that file
// exists, else the argument.
std::string video_graph_path(const std::string& real_graph);

// The TI1K tuning split, by recording: TI1K_IMAGE_0001..0060 and the translation clip are the
// tuning part; images 0061..0120 and the other clips are held out. The images are frames of one
// session in order (neighbours are near-duplicates), so a split by image parity would put one
// moment on both sides.
bool ti1k_tuning(const std::string& name);

// The EgoGestAR tuning split: a swipe video (testvideo_<dir>_<number>) when numbered 1 or 2; a
// non-swipe video when it is the first, third, ... (other_index 0, 2, ...) of the non-swipe
// videos in name order.
bool egogestar_tuning(bool is_swipe, const std::string& number, int other_index);

}  // namespace hf::eval
