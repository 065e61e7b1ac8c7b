// lack_morphology: dilate then erode the hand mask (Lack 2014, Sec. 3.3, Fig. 3.7) so thinly
// segmented fingers become one region, then the reduction of unwanted dilations (Sec. 3.6.2,
// Figs. 3.23-3.25): for each pair of neighbouring fingertips, a background line is drawn from the
// palm circle (where the line from the palm centre to the tips' midpoint crosses it) to the
// midpoint, separating fingers the dilation merged without splitting the palm. The tips and the
// palm come from the previous frame (`@prev`); without them only the dilate/erode is done.
//
// Inputs: segment (HandSegment); palm (PalmCircle, optional, @prev); tips (FingertipSet,
//   optional, @prev)
// Outputs: segment (HandSegment, the repaired mask; the work is restricted to the input's roi
//   grown by the kernels, which gives the same mask as the whole frame)
// Parameters: dilate_px, erode_px (kernel sizes, 0 = skip), cut_px (line thickness, 0 = no
//   reduction of dilations)
//
//   - id: morph
//     type: lack_morphology
//     inputs: { segment: segment.segment, palm: palm.palm@prev, tips: tips.tips@prev }
//     params: { dilate_px: 5, erode_px: 5, cut_px: 2 }
#pragma once

#include "core/mat.hpp"
#include "nodes/hand/lack_types.hpp"

namespace hf::lack {

struct MorphologyParams {
  int dilate_px = 5;
  int erode_px = 5;
  int cut_px = 2;
};

class Morphology final : public Node {
 public:
  using Params = MorphologyParams;
  static NodeSpec spec();
  explicit Morphology(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  MaskPool pool_;
};

// Sec. 3.6.2 on a mask: the cut lines between neighbouring tips (in the order given).
void cut_dilations(cv::Mat& mask, const PalmCircle& palm, const std::vector<cv::Point2f>& tips,
                   int thickness);

}  // namespace hf::lack
