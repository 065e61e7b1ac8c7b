#include "nodes/skin/box_skin_mask.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec BoxSkinMask::spec() {
  return SpecBuilder<BoxSkinMask>("box_skin_mask", "skin")
      .summary(
          "Hand pixels inside each hand box: the box's colours minus its surroundings' "
          "(a per-hand mixture model in Y/Cr/Cb), refined by GrabCut.")
      .reference("per-hand adaptive colour model (issue 23); GrabCut: Rother et al. 2004")
      .input<cv::Mat>("image", "8UC3 BGR image", {"8UC3"})
      .input<HandBoxes>("boxes", "hand boxes (empty or no box = an all-0 mask)")
      .output<cv::Mat>("mask", "8UC1 hand mask (255 = hand), the image's size", {"8UC1"})
      .param(&Params::luma_bins, "luma_bins", "histogram bins in Y", 1, 64)
      .param(&Params::chroma_bins, "chroma_bins", "histogram bins in Cr and in Cb", 2, 64)
      .param(&Params::ring_frac, "ring_frac",
             "the background sample: a ring this fraction of the box's longer side around it", 0.05,
             2)
      .param(&Params::em_iterations, "em_iterations",
             "re-estimations of the hand's share of the box", 1, 100)
      .param(&Params::refine_iterations, "refine_iterations",
             "GrabCut iterations after the colour model (0 = none)", 0, 20)
      .param(&Params::min_keep, "min_keep",
             "GrabCut is kept when its hand area is at least this x the colour model's", 0, 1)
      .param(&Params::max_grow, "max_grow",
             "... and at most this x the colour model's (else the colour model stands)", 1, 100)
      .parallel()
      .example(
          "- id: skin\n  type: box_skin_mask\n  inputs: { image: camera.image, boxes: "
          "boxes.boxes }\n  params: { luma_bins: 4, chroma_bins: 16, ring_frac: 0.3, "
          "refine_iterations: 3 }")
      .build();
}

BoxSkinMask::BoxSkinMask(const Params& p) : p_(p) {
  if (p_.chroma_bins * p_.chroma_bins * p_.luma_bins > (1 << 16))
    throw ConfigError("box_skin_mask: luma_bins x chroma_bins^2 must not exceed 65536");
}

namespace {

// Each pixel's colour bin: (Y luma_bins / 256) chroma_bins^2 + (Cr cb / 256) chroma_bins + ...
cv::Mat colour_codes(const cv::Mat& bgr, const BoxSkinMaskParams& p) {
  cv::Mat ycc;
  cv::cvtColor(bgr, ycc, cv::COLOR_BGR2YCrCb);
  cv::Mat code(bgr.size(), CV_32SC1);
  const int nb = p.chroma_bins, ny = p.luma_bins;
  for (int y = 0; y < ycc.rows; ++y) {
    const cv::Vec3b* s = ycc.ptr<cv::Vec3b>(y);
    int* d = code.ptr<int>(y);
    for (int x = 0; x < ycc.cols; ++x)
      d[x] = (s[x][0] * ny / 256) * nb * nb + (s[x][1] * nb / 256) * nb + s[x][2] * nb / 256;
  }
  return code;
}

cv::Rect grown(const cv::Rect& r, double frac, cv::Size size) {
  const int g = static_cast<int>(std::lround(frac * std::max(r.width, r.height)));
  return cv::Rect(r.x - g, r.y - g, r.width + 2 * g, r.height + 2 * g) & cv::Rect({0, 0}, size);
}

// Step 2 on the codes: the box's posterior mask (0/255, the box's size).
cv::Mat posterior_mask(const cv::Mat& code, const cv::Rect& box, const cv::Mat& in_boxes,
                       const cv::Rect& ring, const BoxSkinMaskParams& p) {
  const int n = p.luma_bins * p.chroma_bins * p.chroma_bins;
  std::vector<double> hbox(n, 0), hb(n, 0);
  for (int y = ring.y; y < ring.br().y; ++y) {
    const int* c = code.ptr<int>(y);
    const uchar* in = in_boxes.ptr<uchar>(y);
    for (int x = ring.x; x < ring.br().x; ++x) {
      if (box.contains({x, y}))
        hbox[c[x]] += 1;
      else if (!in[x])
        hb[c[x]] += 1;
    }
  }
  double sbox = 0, sb = 0;
  for (int k = 0; k < n; ++k) sbox += hbox[k], sb += hb[k];
  cv::Mat out = cv::Mat::zeros(box.size(), CV_8UC1);
  if (sbox == 0) return out;
  // Smoothing of the background's histogram: a colour the ring never shows is not proof of hand
  // when the ring is small (1e-3 of a count per bin, as the prototype's).
  for (int k = 0; k < n; ++k) hbox[k] /= sbox, hb[k] = (hb[k] + 1e-3) / (sb + 1e-3 * n);
  std::vector<double> post(n, 0);
  double a = 0.5;
  for (int it = 0; it < p.em_iterations; ++it) {
    double sh = 0;
    std::vector<double> h(n);
    for (int k = 0; k < n; ++k) sh += h[k] = std::max(0.0, hbox[k] - (1 - a) * hb[k]);
    double mean = 0;
    for (int k = 0; k < n; ++k) {
      const double hk = sh > 0 ? h[k] / sh : 0;
      post[k] = a * hk / (a * hk + (1 - a) * hb[k] + 1e-12);
      mean += hbox[k] * post[k];  // the mean posterior over the box's pixels
    }
    a = std::clamp(mean, 0.05, 0.95);
  }
  for (int y = 0; y < box.height; ++y) {
    const int* c = code.ptr<int>(box.y + y) + box.x;
    uchar* d = out.ptr<uchar>(y);
    for (int x = 0; x < box.width; ++x) d[x] = post[c[x]] > 0.5 ? 255 : 0;
  }
  return out;
}

}  // namespace

cv::Mat box_colour_posterior(const cv::Mat& bgr, const cv::Rect& box,
                             const std::vector<cv::Rect>& all_boxes, const BoxSkinMaskParams& p) {
  CV_Assert(bgr.type() == CV_8UC3);
  const cv::Rect b = box & cv::Rect({0, 0}, bgr.size());
  if (b.empty()) return {};
  cv::Mat in_boxes = cv::Mat::zeros(bgr.size(), CV_8UC1);
  for (const cv::Rect& r : all_boxes) in_boxes(r & cv::Rect({0, 0}, bgr.size())).setTo(255);
  in_boxes(b).setTo(255);
  return posterior_mask(colour_codes(bgr, p), b, in_boxes, grown(b, p.ring_frac, bgr.size()), p);
}

cv::Mat box_skin_mask(const cv::Mat& bgr, const std::vector<cv::Rect>& boxes,
                      const BoxSkinMaskParams& p) {
  CV_Assert(bgr.type() == CV_8UC3);
  const cv::Rect all({0, 0}, bgr.size());
  cv::Mat out = cv::Mat::zeros(bgr.size(), CV_8UC1);
  if (boxes.empty()) return out;
  const cv::Mat code = colour_codes(bgr, p);
  cv::Mat in_boxes = cv::Mat::zeros(bgr.size(), CV_8UC1);
  for (const cv::Rect& r : boxes) in_boxes(r & all).setTo(255);
  for (const cv::Rect& r : boxes) {
    const cv::Rect box = r & all;
    if (box.width < 2 || box.height < 2) continue;
    const cv::Rect ring = grown(box, p.ring_frac, bgr.size());
    cv::Mat hand = posterior_mask(code, box, in_boxes, ring, p);
    const int colour_area = cv::countNonZero(hand);
    const int box_area = box.area();
    // GrabCut needs both classes to start from.
    if (p.refine_iterations > 0 && colour_area > 20 && box_area - colour_area > 20) {
      cv::Mat gc(ring.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
      const cv::Rect local(box.tl() - ring.tl(), box.size());
      gc(local).setTo(cv::GC_PR_BGD);
      gc(local).setTo(cv::GC_PR_FGD, hand);
      cv::Mat bgd, fgd;
      // GrabCut seeds its mixtures by k-means from OpenCV's per-thread generator: a fixed state
      // makes the mask the same whichever thread and frame order the node runs in.
      cv::theRNG().state = 0x2545F4914F6CDD1DULL;
      try {
        cv::grabCut(bgr(ring), gc, cv::Rect(), bgd, fgd, p.refine_iterations,
                    cv::GC_INIT_WITH_MASK);
        const cv::Mat refined = (gc(local) == cv::GC_FGD) | (gc(local) == cv::GC_PR_FGD);
        const int area = cv::countNonZero(refined);
        if (area >= p.min_keep * colour_area && area <= p.max_grow * colour_area) hand = refined;
      } catch (const cv::Exception&) {
        // GrabCut refuses degenerate samples (a class with too few distinct colours for its
        // Gaussian mixture): the colour model stands.
      }
    }
    out(box) |= hand;
  }
  return out;
}

void BoxSkinMask::process(ProcessContext& ctx) {
  const cv::Mat& image = require_mat(ctx, "image", CV_8UC3);
  const HandBoxes* boxes = ctx.get<HandBoxes>("boxes");
  ctx.emit("mask", box_skin_mask(image, boxes ? boxes->boxes : std::vector<cv::Rect>{}, p_));
}

HF_REGISTER_NODE(BoxSkinMask)

}  // namespace hf::nodes
