#include "nodes/render/finger_count_overlay.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/types/hand_types.hpp"

namespace hf::nodes {

NodeSpec FingerCountOverlay::spec() {
  return SpecBuilder<FingerCountOverlay>("finger_count_overlay", "render")
      .summary("Counted hands drawn on the image: box, tips, count and which fingers.")
      .reference("issue 23")
      .input<cv::Mat>("image", "8UC3 BGR image", {"8UC3"})
      .optional_input<FingerCounts>("counts", "the counted hands (empty = no hand)")
      .output<cv::Mat>("image", "a copy with the hands drawn")
      .parallel()
      .example(
          "- id: overlay\n  type: finger_count_overlay\n  inputs: { image: camera.image, counts: "
          "count.counts }")
      .build();
}

void FingerCountOverlay::process(ProcessContext& ctx) {
  cv::Mat out = require_mat(ctx, "image", CV_8UC3).clone();
  const double scale = std::max(0.4, out.cols / 800.0);
  const int thick = std::max(1, static_cast<int>(2 * scale));
  const auto* counts = ctx.get<FingerCounts>("counts");
  if (!counts || counts->hands.empty()) {
    cv::putText(out, "no hand", {10, static_cast<int>(30 * scale)}, cv::FONT_HERSHEY_SIMPLEX, scale,
                {0, 0, 255}, thick);
  } else {
    static constexpr char kInitials[5] = {'T', 'I', 'M', 'R', 'L'};
    for (const FingerCount& h : counts->hands) {
      cv::rectangle(out, h.box, {0, 255, 0}, thick);
      for (const cv::Point2f& t : h.tips)
        cv::circle(out, t, std::max(3, static_cast<int>(5 * scale)), {0, 0, 255}, cv::FILLED);
      std::string label = std::to_string(h.count) + " ";
      for (int k = 0; k < 5; ++k)
        if (h.extended[static_cast<size_t>(k)]) label += kInitials[k];
      const cv::Point at(h.box.x, std::max(static_cast<int>(25 * scale), h.box.y - 6));
      cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, scale, {0, 0, 255}, thick);
    }
  }
  ctx.emit("image", std::move(out));
}

HF_REGISTER_NODE(FingerCountOverlay)

}  // namespace hf::nodes
