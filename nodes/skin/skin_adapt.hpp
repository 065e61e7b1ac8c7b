// skin_mask's adapt (see skin_mask.hpp): the previous hand's CrCb histogram against its
// surroundings', added to the eq.-(1) mask of the track window.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "nodes/skin/skin_mask.hpp"

namespace hf::nodes {

// adapt's addition to an eq.-(1) mask `mask` (8UC1 0/255, in place) of the window whose chroma
// (skin_threshold_chroma's 16UC1 Cr << 8 | Cb) is `chroma`: `hand` is the previous frame's hand
// contour in the window's coordinates. No-op when either sample has fewer than 25 pixels (of the
// quarter sampled). wide: as for skin_threshold_fused (the decision by AVX2 byte shuffles where the
// loose box holds at most 256 bins); the same mask either way.
void skin_adapt(const cv::Mat& chroma, const std::vector<cv::Point>& hand, const SkinMaskParams& p,
                cv::Mat& mask, bool wide = true);
// adapt's samples for a window of size `window` at half resolution (pixel (x, y) stands for the
// window's (2 x, 2 y)), 8UC1 0/255: inner = the contour `hand` filled (cv::fillPoly), eroded by a
// square of 2 ((adapt_inner_px + 1) / 2) + 1 (the hand sample); outer = the fill dilated likewise
// by adapt_outer_px (the background sample is where outer is 0). cv::erode/dilate's results.
void skin_adapt_samples(cv::Size window, const std::vector<cv::Point>& hand,
                        const SkinMaskParams& p, cv::Mat& inner, cv::Mat& outer);

}  // namespace hf::nodes
