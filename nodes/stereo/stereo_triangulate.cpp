#include "nodes/stereo/stereo_triangulate.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/param_rules.hpp"
#include "core/registry.hpp"
#include "nodes/stereo/calibration_file.hpp"

namespace hf::nodes {

NodeSpec StereoTriangulate::spec() {
  return SpecBuilder<StereoTriangulate>("stereo_triangulate", "stereo")
      .summary(
          "Palm centre, middle fingertip and thumb tip in 3D from rectified disparity with Q "
          "(eq. (2)); rejects pairs that are not a hand.")
      .reference("Ng, Tan, Wong, Sec. III-D, eq. (2)")
      .input<HandFeatures2D>("left", "features of the rectified left view")
      .input<HandFeatures2D>("right", "features of the rectified right view")
      .optional_input<cv::Mat>("left_image", "8UC3 rectified left image (for refinement)", {"8UC3"})
      .optional_input<cv::Mat>("right_image", "8UC3 rectified right image (for refinement)",
                               {"8UC3"})
      .optional_input<cv::Mat>(
          "right_raw", "8UC3 raw right view: rectified here in the rows refinement uses", {"8UC3"})
      .output<HandFeatures3D>("points", "the three points in the rectified left camera frame (mm)")
      .param(&Params::calibration, "calibration",
             "stereo calibration YAML (Q); relative: first under the run's output folder")
      .param(&Params::max_row_diff_px, "max_row_diff_px",
             "largest row difference of corresponding features", 0, 1000)
      .param(&Params::min_hand_mm, "min_hand_mm", "shortest palm-to-middle-tip distance", 0, 1e4)
      .param(&Params::max_hand_mm, "max_hand_mm", "longest palm-to-middle-tip distance", 0, 1e4)
      .param(&Params::refine_px, "refine_px",
             "refine each disparity by patch correlation within +-this (0 = the paper's)", 0, 200)
      .param(&Params::patch_px, "patch_px", "correlation patch size (odd)", 3, 101)
      .param(&Params::inset_ratio, "inset_ratio",
             "fingertip patches move this many palm radii towards the palm", 0, 5)
      .choice(&Params::palm_channel, "palm_channel",
              "channel the palm patch is correlated in: grey, or cr (chroma: steadier under "
              "specular highlights; needs the colour views)",
              {"grey", "cr"})
      .choice(&Params::image_point, "image_point",
              "the left-image point of each feature eq. (2) reprojects: left (the left view's "
              "feature) or mean (of it and the right view's feature moved by the disparity)",
              {"left", "mean"})
      .parallel()
      .example(
          "- id: points\n  type: stereo_triangulate\n  inputs: { left: "
          "features_left.features, right: features_right.features }\n"
          "  params: { calibration: stereo_rig.yml }")
      .check([](const Params& p) {
        return rules::not_above("min_hand_mm", p.min_hand_mm, "max_hand_mm", p.max_hand_mm);
      })
      .build();
}

cv::Point3d reproject_eq2(const cv::Matx44d& Q, cv::Point2d left, double disparity) {
  const cv::Vec4d h = Q * cv::Vec4d(left.x, left.y, disparity, 1.0);
  return {h[0] / h[3], h[1] / h[3], h[2] / h[3]};
}

void match_ccoeff_normed(const cv::Mat& image, const cv::Mat& templ, cv::Mat& result) {
  CV_Assert(image.type() == CV_8UC1 && templ.type() == CV_8UC1 && templ.rows <= image.rows &&
            templ.cols <= image.cols && !templ.empty());
  result.create(image.rows - templ.rows + 1, image.cols - templ.cols + 1, CV_32F);
  const int th = templ.rows, tw = templ.cols;
  const double area = double(th) * tw, inv_area = 1.0 / area;
  int64_t ts = 0, ts2 = 0;
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) {
      const int v = templ.at<uint8_t>(y, x);
      ts += v;
      ts2 += v * v;
    }
  // As OpenCV: the template's mean and variance (meanStdDev), all 1 for a flat template.
  const double t_mean = double(ts) * inv_area;
  const double t_var = std::max(double(ts2) * inv_area - t_mean * t_mean, 0.0);
  if (t_var < DBL_EPSILON) {
    result.setTo(1);
    return;
  }
  const double t_norm = std::sqrt(t_var) / std::sqrt(inv_area);
  for (int ry = 0; ry < result.rows; ++ry) {
    float* out = result.ptr<float>(ry);
    for (int rx = 0; rx < result.cols; ++rx) {
      int64_t cc = 0, ws = 0, ws2 = 0;
      for (int y = 0; y < th; ++y) {
        const uint8_t* a = image.ptr<uint8_t>(ry + y) + rx;
        const uint8_t* b = templ.ptr<uint8_t>(y);
        int row_cc = 0, row_s = 0, row_s2 = 0;  // < 2^31 for rows up to 33000 px
        for (int x = 0; x < tw; ++x) {
          row_cc += a[x] * b[x];
          row_s += a[x];
          row_s2 += a[x] * a[x];
        }
        cc += row_cc;
        ws += row_s;
        ws2 += row_s2;
      }
      const double wnd_mean2 = double(ws) * double(ws) * inv_area;
      double num = double(cc) - double(ws) * t_mean;
      const double wnd_sum2 = double(ws2), diff2 = std::max(wnd_sum2 - wnd_mean2, 0.0);
      const double t = diff2 <= std::min(0.5, 10 * FLT_EPSILON * wnd_sum2)
                           ? 0.0  // a flat window (OpenCV: "avoid rounding errors")
                           : std::sqrt(diff2) * t_norm;
      if (std::abs(num) < t)
        num /= t;
      else if (std::abs(num) < t * 1.125)
        num = num > 0 ? 1 : -1;
      else
        num = 0;
      out[rx] = static_cast<float>(num);
    }
  }
}

double refine_disparity(const cv::Mat& left, const cv::Mat& right, cv::Point2d p, double d0,
                        int range, int patch, PatchChannel channel) {
  const int h = patch / 2;
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  const int xr0 = static_cast<int>(std::lround(p.x - d0)) - range;  // search start, right image
  const cv::Rect tpl(x - h, y - h, 2 * h + 1, 2 * h + 1);
  const cv::Rect strip(xr0 - h, y - h, 2 * range + 2 * h + 1, 2 * h + 1);
  const cv::Rect lb(0, 0, left.cols, left.rows), rb(0, 0, right.cols, right.rows);
  if ((tpl & lb) != tpl || (strip & rb) != strip) return d0;
  // Colour views: grey (or Cr) of just the patch and the strip (the same pixels as a whole
  // conversion).
  const auto in_channel = [channel](const cv::Mat& m, cv::Rect r) {
    if (m.type() != CV_8UC3) return m(r);
    cv::Mat g;
    if (channel == PatchChannel::cr) {
      cv::Mat ycrcb;
      cv::cvtColor(m(r), ycrcb, cv::COLOR_BGR2YCrCb);
      cv::extractChannel(ycrcb, g, 1);
    } else {
      cv::cvtColor(m(r), g, cv::COLOR_BGR2GRAY);
    }
    return g;
  };
  cv::Mat score;
  match_ccoeff_normed(in_channel(right, strip), in_channel(left, tpl), score);
  double best = 0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  if (!(best > 0.5)) return d0;  // NaN for a flat patch, or no convincing match
  double sub = 0;
  if (at.x > 0 && at.x + 1 < score.cols) {
    const double a = score.at<float>(0, at.x - 1), b = score.at<float>(0, at.x),
                 c = score.at<float>(0, at.x + 1);
    const double den = a - 2 * b + c;
    if (den < 0) sub = 0.5 * (a - c) / den;
  }
  // The patch is centred on pixel x, so this is the disparity there; the point's fraction
  // (p.x - x) moves both views alike on a smooth surface and does not change it.
  const double xr = xr0 + at.x + sub;
  return x - xr;
}

namespace {

// The rows the refinement patches of the three features use (their rows +- half a patch and a
// margin), clipped to the image.
cv::Range patch_rows(const cv::Point2d (&pts)[3], int patch_px, int image_rows) {
  double y0 = 1e9, y1 = -1e9;
  for (const auto& q : pts) {
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  }
  const int h = patch_px / 2 + 2;
  const int r0 = std::max(0, static_cast<int>(std::floor(y0)) - h);
  return {r0, std::max(r0, std::min(image_rows, static_cast<int>(std::ceil(y1)) + h + 1))};
}

}  // namespace

void StereoTriangulate::open(const NodeEnv& env) {
  const synth::StereoRig rig = load_calibration(p_.calibration, env);
  cv::Mat q;
  rig.Q.convertTo(q, CV_64F);
  Q_ = cv::Matx44d(q.ptr<double>());
  cv::initUndistortRectifyMap(rig.M2, rig.D2, rig.R2, rig.P2, rig.size, CV_16SC2, right_map1_,
                              right_map2_);
}

void StereoTriangulate::process(ProcessContext& ctx) {
  const HandFeatures2D* l = ctx.get<HandFeatures2D>("left");
  const HandFeatures2D* r = ctx.get<HandFeatures2D>("right");
  if (!l || !r || !l->labelled() || !r->labelled()) return;
  const cv::Point2d pl[3] = {l->palm, l->tips[l->middle], l->tips[l->thumb]};
  const cv::Point2d pr[3] = {r->palm, r->tips[r->middle], r->tips[r->thumb]};
  const cv::Mat* li = ctx.get<cv::Mat>("left_image");
  const cv::Mat* ri = ctx.get<cv::Mat>("right_image");
  const cv::Mat* raw = ri ? nullptr : ctx.get<cv::Mat>("right_raw");
  // The images the patches are correlated in: the colour views as they are (refine_disparity
  // converts the patch and the strip to grey or Cr), or, with right_raw, bands of rows (the
  // features' rows +- the patch), the right one rectified here: grey, or colour when the palm
  // patch is correlated in Cr.
  cv::Mat lg, rg;
  const bool palm_cr = p_.palm_channel == "cr";
  const bool views_mean = p_.image_point == "mean";
  if (p_.refine_px > 0 && li && (ri || raw)) {
    check_mat(*li, CV_8UC3, "input 'left_image'");
    check_mat(ri ? *ri : *raw, CV_8UC3, ri ? "input 'right_image'" : "input 'right_raw'");
    if (li->size() != (ri ? *ri : *raw).size())
      throw RuntimeError(
          std::string("inputs 'left_image' and '") + (ri ? "right_image" : "right_raw") +
          "' differ in size: " + describe_mat(*li) + " vs " + describe_mat(ri ? *ri : *raw));
    if (raw && raw->size() != right_map1_.size())
      throw RuntimeError("input 'right_raw': expected the calibrated size " +
                         std::to_string(right_map1_.cols) + "x" + std::to_string(right_map1_.rows) +
                         ", got " + describe_mat(*raw));
    if (ri) {
      lg = *li;
      rg = *ri;
    } else {  // bands of rows: in colour for a Cr palm patch (refine_disparity converts each
              // patch), else grey
      const auto into = [palm_cr](const cv::Mat& bgr, cv::Mat dst) {
        if (palm_cr)
          bgr.copyTo(dst);
        else
          cv::cvtColor(bgr, dst, cv::COLOR_BGR2GRAY);
      };
      lg = cv::Mat::zeros(li->size(), palm_cr ? CV_8UC3 : CV_8UC1);
      rg = cv::Mat::zeros(li->size(), lg.type());
      const cv::Range rows = patch_rows(pl, p_.patch_px, li->rows);
      if (rows.size() > 0) {  // rectify just these rows: remap is per output pixel, so exact
        into((*li)(rows, cv::Range::all()), lg(rows, cv::Range::all()));
        cv::Mat band;
        cv::remap(*raw, band, right_map1_.rowRange(rows), right_map2_.rowRange(rows),
                  cv::INTER_LINEAR, cv::BORDER_CONSTANT);
        into(band, rg(rows, cv::Range::all()));
      }
    }
  }
  cv::Point3d out[3];
  double disp[3];
  for (int i = 0; i < 3; ++i) {
    disp[i] = pl[i].x - pr[i].x;
    if (disp[i] <= 0 || std::abs(pl[i].y - pr[i].y) > p_.max_row_diff_px) return;
    if (!lg.empty()) {
      cv::Point2d q = pl[i];
      if (i > 0) {  // a fingertip: correlate a patch on the finger, just inside the tip
        const cv::Point2d to_palm = cv::Point2d(l->palm) - q;
        const double len = cv::norm(to_palm);
        if (len > 0) q += to_palm * (p_.inset_ratio * l->palm_radius / len);
      }
      disp[i] = refine_disparity(lg, rg, q, disp[i], p_.refine_px, p_.patch_px,
                                 i == 0 && palm_cr ? PatchChannel::cr : PatchChannel::grey);
      if (disp[i] <= 0) return;
    }
    // The left-image point eq. (2) reprojects: the left feature, or the mean of it and the right
    // feature moved into the left view by the disparity.
    const cv::Point2d at =
        views_mean ? cv::Point2d((pl[i].x + pr[i].x + disp[i]) / 2, (pl[i].y + pr[i].y) / 2)
                   : pl[i];
    out[i] = reproject_eq2(Q_, at, disp[i]);
  }
  const double hand = cv::norm(out[1] - out[0]);
  if (hand < p_.min_hand_mm || hand > p_.max_hand_mm) return;
  HandFeatures3D f;
  f.palm = out[0];
  f.middle = out[1];
  f.thumb = out[2];
  f.disparity_palm = disp[0];
  f.disparity_middle = disp[1];
  f.disparity_thumb = disp[2];
  ctx.emit("points", f);
}

HF_REGISTER_NODE(StereoTriangulate)

}  // namespace hf::nodes
