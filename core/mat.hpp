// cv::Mat as a port type ("Mat"), its JSON form (a summary, not the pixels), and the checks
// every image-consuming node makes at its boundary: an empty or wrongly typed image is an error
// that names the port and what was expected.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <string_view>

#include "core/node.hpp"

HF_DECLARE_TYPE(cv::Mat, "Mat")

namespace nlohmann {
template <>
struct adl_serializer<cv::Mat> {
  static void to_json(json& j, const cv::Mat& m);
};
}  // namespace nlohmann

namespace hf {

// Image buffers come and go every frame. glibc serves a block above its mmap threshold (128 KiB,
// raised only after such a block is freed) with a fresh mapping whose pages all fault on first
// touch: a 640x480 mask allocated per frame cost a node 3-8x its work on input that never frees a
// large block (Lack 2014 on pre-rendered frames: 156 fps, 475 fps with the threshold raised).
// This serves blocks up to 32 MiB (glibc's maximum) from the heap, where freed ones are reused,
// and trims the heap only beyond 64 MiB free; HANDFLOW_MALLOC=default makes it a no-op (glibc's
// behaviour, and GLIBC_TUNABLES then apply). A process-wide setting, so the library never makes
// it by itself: the handflow binary, the tests and the benchmarks call it at start
// (core/allocator_tuning.cpp); an application embedding the engine decides for itself.
void tune_allocator();

// "640x480 8UC3", or "empty".
std::string describe_mat(const cv::Mat& m);

// The Mat on `port`, checked: present, non-empty, and of `cv_type` (e.g. CV_8UC3; -1 = any
// type). Throws RuntimeError: "input 'depth': expected a 16UC1 image, got 640x480 8UC3".
const cv::Mat& require_mat(const ProcessContext& ctx, std::string_view port, int cv_type = -1);
// True when `m` is the only header on its pixels (cv::Mat's reference count is 1; false for
// pixels it does not own). Another thread may drop a reference at any time: read atomically.
bool only_header(const cv::Mat& m);
// The Mat on `port` (checked as require_mat does) as an image this node may write: the input's
// own Mat when it may be taken (ProcessContext::take: the spec marks the port `.takes()`, this
// node is the frame's last reader) and no other Mat shares its pixels; else a deep copy. So a
// node that draws on its input costs no copy where the graph allows it. References to the
// input's Mat are invalid afterwards.
cv::Mat writable_mat(ProcessContext& ctx, std::string_view port, int cv_type = -1);
// The same check for a Mat from elsewhere; `what` names it in the message.
void check_mat(const cv::Mat& m, int cv_type, std::string_view what);
// Two images a node reads pixel for pixel together (a mask and the depth it was cut from, colour
// and depth) must have the same size: throws RuntimeError naming both ("input 'depth' is
// 320x240 16UC1 but input 'segment' mask is 640x480 8UC1: ..."), never reads past the smaller.
void check_same_size(const cv::Mat& a, std::string_view a_what, const cv::Mat& b,
                     std::string_view b_what);

}  // namespace hf
