#include "nodes/fingertip/hand_skin_mask.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/skin/bit_image.hpp"
#include "nodes/skin/skin_mask.hpp"

namespace hf::nodes {

NodeSpec HandSkinMask::spec() {
  return SpecBuilder<HandSkinMask>("hand_skin_mask", "fingertip")
      .summary(
          "Skin mask for real first-person views: eq. (1)'s YCbCr box, the brighter Otsu class "
          "of its luminance, clipped highlights touching the skin, opening and closing.")
      .reference("002_... (ESP32 first-person system), Sec. II-F; Ng, Tan, Wong, eq. (1)")
      .input<cv::Mat>("image", "8UC3 BGR image", {"8UC3"})
      .output<cv::Mat>("mask", "8UC1 skin mask (255 = skin)", {"8UC1"})
      .param(&Params::cb_min, "cb_min", "lowest skin Cb", 0, 255)
      .param(&Params::cb_max, "cb_max", "highest skin Cb", 0, 255)
      .param(&Params::cr_min, "cr_min", "lowest skin Cr", 0, 255)
      .param(&Params::cr_max, "cr_max", "highest skin Cr", 0, 255)
      .choice(&Params::luma_split, "luma_split",
              "keep only the brighter Otsu class of the candidates' luminance", {"otsu", "none"})
      .param(&Params::clip_luma, "clip_luma", "a pixel this bright with neutral chroma is clipped",
             0, 256)
      .param(&Params::clip_chroma, "clip_chroma", "neutral: |Cr-128| and |Cb-128| at most", 0, 127)
      .param(&Params::max_highlight_frac, "max_highlight_frac",
             "largest clipped blob taken as skin, as a fraction of the image", 0, 1)
      .param(&Params::open_px, "open_px", "opening kernel size (0 = none)", 0, 51)
      .param(&Params::close_px, "close_px", "closing kernel size (0 = none)", 0, 51)
      .parallel()
      .example(
          "- id: skin\n  type: hand_skin_mask\n  inputs: { image: camera.image }\n"
          "  params: { luma_split: otsu, clip_luma: 250, open_px: 7 }")
      .check(
          [](const Params& p) { return rules::not_above("cb_min", p.cb_min, "cb_max", p.cb_max); })
      .check(
          [](const Params& p) { return rules::not_above("cr_min", p.cr_min, "cr_max", p.cr_max); })
      .build();
}

HandSkinMask::HandSkinMask(const Params& p) : p_(p) {}

int otsu_threshold(const cv::Mat& grey, const cv::Mat& mask) {
  double hist[256] = {0};
  double total = 0, sum = 0;
  for (int r = 0; r < grey.rows; ++r) {
    const uchar* g = grey.ptr<uchar>(r);
    const uchar* m = mask.ptr<uchar>(r);
    for (int c = 0; c < grey.cols; ++c)
      if (m[c]) hist[g[c]] += 1;
  }
  for (int i = 0; i < 256; ++i) total += hist[i], sum += i * hist[i];
  if (total < 2) return -1;
  // Otsu (1979): the threshold maximising the between-class variance w0 w1 (mu0 - mu1)^2.
  double w0 = 0, sum0 = 0, best = -1;
  int best_t = -1;
  for (int t = 0; t < 255; ++t) {
    w0 += hist[t];
    sum0 += t * hist[t];
    const double w1 = total - w0;
    if (w0 == 0 || w1 == 0) continue;
    const double mu0 = sum0 / w0, mu1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (mu0 - mu1) * (mu0 - mu1);
    if (between > best) best = between, best_t = t;
  }
  return best_t;
}

cv::Mat hand_skin_mask(const cv::Mat& bgr, const HandSkinMaskParams& p) {
  cv::Mat ycrcb, skin;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);  // channel order Y, Cr, Cb
  cv::inRange(ycrcb, cv::Scalar(0, p.cr_min, p.cb_min), cv::Scalar(255, p.cr_max, p.cb_max), skin);
  cv::Mat luma;
  cv::extractChannel(ycrcb, luma, 0);
  if (p.luma_split == "otsu") {
    const int t = otsu_threshold(luma, skin);
    if (t >= 0) skin &= luma > t;
  }
  if (p.clip_luma <= 255 && p.max_highlight_frac > 0) {
    cv::Mat clipped, labels, stats, centroids;
    cv::inRange(ycrcb, cv::Scalar(p.clip_luma, 128 - p.clip_chroma, 128 - p.clip_chroma),
                cv::Scalar(255, 128 + p.clip_chroma, 128 + p.clip_chroma), clipped);
    cv::Mat near_skin;
    cv::dilate(skin, near_skin, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
    // Labelling only when some clipped pixel touches the skin (most frames have none).
    std::vector<cv::Point> touching;
    cv::findNonZero(clipped & near_skin, touching);
    const int n = touching.empty() ? 0
                                   : cv::connectedComponentsWithStats(clipped, labels, stats,
                                                                      centroids, 8, CV_32S);
    const double max_area = p.max_highlight_frac * static_cast<double>(clipped.total());
    std::vector<uchar> keep(static_cast<size_t>(std::max(n, 1)), 0);
    for (const cv::Point& q : touching) {
      const int l = labels.at<int>(q);
      if (keep[static_cast<size_t>(l)] || stats.at<int>(l, cv::CC_STAT_AREA) > max_area) continue;
      keep[static_cast<size_t>(l)] = 1;
      const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                         stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
      skin(box).setTo(255, labels(box) == l);
    }
  }
  // Same result as morphologyEx open then close with ellipses, on a bit-packed copy.
  return binary_open_close(skin, p.open_px, p.close_px);
}

void HandSkinMask::process(ProcessContext& ctx) {
  ctx.emit("mask", hand_skin_mask(require_mat(ctx, "image", CV_8UC3), p_));
}

HF_REGISTER_NODE(HandSkinMask)

}  // namespace hf::nodes
