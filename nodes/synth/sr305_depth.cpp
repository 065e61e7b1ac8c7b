#include "nodes/synth/sr305_depth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "nodes/synth/sequences.hpp"

namespace hf::synth {
namespace {

constexpr float kInfDepth = std::numeric_limits<float>::infinity();

float uniform(uint64_t h) {
  return static_cast<float>(h & 0xffffff) * (1.0f / 16777216.0f);
}

}  // namespace

cv::Mat sr305_depth(const Buffers& buf, const DepthModel& range, const Sr305Model& model,
                    const NoiseTable& noise, uint64_t key) {
  const int W = buf.depth.cols, H = buf.depth.rows;
  const float fb = static_cast<float>(range.focal_px * range.projector_baseline_mm);
  const float zmin = static_cast<float>(range.min_mm),
              zmax = static_cast<float>(std::min(range.max_mm, model.max_mm));
  // Occluding edges: a step to a neighbour. `edge` holds the near side's depth for pixels on the
  // far side of a step (where mixed readings come from) and marks both sides.
  cv::Mat near_side(H, W, CV_32F, cv::Scalar(0));
  cv::Mat edge(H, W, CV_8U, cv::Scalar(0));
  for (int v = 0; v < H; ++v) {
    const float* z = buf.depth.ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      const float zz = z[u];
      for (const cv::Point d : {cv::Point(1, 0), cv::Point(0, 1)}) {
        const int u2 = u + d.x, v2 = v + d.y;
        if (u2 >= W || v2 >= H) continue;
        const float z2 = buf.depth.at<float>(v2, u2);
        const bool inf1 = !(zz < kInfDepth), inf2 = !(z2 < kInfDepth);
        if (inf1 && inf2) continue;
        const float lo = std::min(zz, z2), hi = std::max(zz, z2);
        if (!(inf1 || inf2) && hi - lo <= std::max(static_cast<float>(model.jump_mm), 0.03f * lo))
          continue;
        edge.at<uint8_t>(v, u) = edge.at<uint8_t>(v2, u2) = 1;
        // The far pixel of the pair sees a mix of the two surfaces.
        const cv::Point far = zz > z2 ? cv::Point(u, v) : cv::Point(u2, v2);
        if (!(inf1 || inf2)) near_side.at<float>(far) = lo;
      }
    }
  }
  cv::Mat edge_band;
  cv::dilate(edge, edge_band, cv::Mat(), cv::Point(-1, -1), std::max(0, model.edge_px - 1));
  // Surface holes: small clusters, seeded at random.
  cv::Mat holes(H, W, CV_8U, cv::Scalar(0));
  const uint64_t hole_key = mix64(key ^ 0x5305ull);
  for (int v = 0; v + 1 < H; ++v)
    for (int u = 0; u + 1 < W; ++u)
      if (uniform(mix64(hole_key + static_cast<uint64_t>(v) * W + u)) < model.hole_rate)
        holes(cv::Rect(u, v, 2, 2)).setTo(1);
  // The nearest surface within far_edge_px: a reading far behind it is on the far side of an
  // occluding edge, where the SR305's filter leaves the band empty.
  cv::Mat nearest;
  if (model.far_edge_px > 0 && model.far_drop > 0)
    cv::erode(buf.depth, nearest,
              cv::getStructuringElement(
                  cv::MORPH_RECT, cv::Size(2 * model.far_edge_px + 1, 2 * model.far_edge_px + 1)));
  const cv::Mat g = noise.gaussian(key);
  cv::Mat out(H, W, CV_16U, cv::Scalar(0));
  const float k = static_cast<float>(model.noise_mm / (600.0 * 600.0));
  for (int v = 0; v < H; ++v) {
    const float* z = buf.depth.ptr<float>(v);
    const float* gn = g.ptr<float>(v);
    uint16_t* o = out.ptr<uint16_t>(v);
    float min_up = std::numeric_limits<float>::infinity();
    const uint64_t row_key = mix64(key ^ static_cast<uint64_t>(v) << 20);
    for (int u = W - 1; u >= 0; --u) {
      const float zz = z[u];
      if (!(zz < kInfDepth)) continue;
      const float up = u - fb / zz;  // the projector's shadow, as in the Kinect model
      const bool shadow = up > min_up + 0.5f;
      min_up = std::min(min_up, up);
      if (shadow || zz < zmin || zz > zmax || holes.at<uint8_t>(v, u)) continue;
      const uint64_t h = mix64(row_key + static_cast<uint64_t>(u));
      float reading = zz;
      const float zn = near_side.at<float>(v, u);
      if (edge.at<uint8_t>(v, u) && zn > 0 && uniform(h >> 24) < model.flying)
        reading = zn + (zz - zn) * (0.2f + 0.6f * uniform(h >> 40));  // a mixed return
      else if (edge_band.at<uint8_t>(v, u) && uniform(h) < model.edge_drop)
        continue;
      else if (!nearest.empty()) {
        const float zn_near = nearest.at<float>(v, u);
        if (zz - zn_near > std::max(static_cast<float>(model.jump_mm), 0.03f * zn_near) &&
            uniform(h >> 12) < model.far_drop)
          continue;
      }
      o[u] = cv::saturate_cast<uint16_t>(reading + k * reading * reading * gn[u]);
    }
  }
  return out;
}

}  // namespace hf::synth
