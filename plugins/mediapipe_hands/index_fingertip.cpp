#include "plugins/mediapipe_hands/index_fingertip.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "nodes/screen/screen_types.hpp"
#include "nodes/types/hand_types.hpp"
#include "plugins/mediapipe_hands/hand_geometry.hpp"

namespace handflow::mp {

hf::NodeSpec IndexFingertipNode::spec() {
  return hf::SpecBuilder<IndexFingertipNode>("mp_index_fingertip", "mediapipe")
      .summary(
          "The index fingertip (landmark 8) of MediaPipe hand landmarks as a Fingertip, "
          "optionally only inside the screen region; optionally moved along/across the finger "
          "to another dataset's tip convention.")
      .input<hf::HandLandmarks>("landmarks", "21 hand keypoints (mp_hand_landmarks)")
      .optional_input<hf::ScreenQuad>("region", "when connected, the tip must lie inside it")
      .output<hf::Fingertip>("tip", "index fingertip, finger 1 (empty when none)")
      .param(&Params::min_presence, "min_presence", "no tip below this hand presence", 0.0, 1.0)
      .param(&Params::require_region, "require_region",
             "no tip while the region input is empty (no screen found)")
      .param(&Params::tip_along, "tip_along",
             "label-convention adapter: move the tip along landmarks 7->8 by this fraction of "
             "their distance (0 = landmark 8, < 0 towards the DIP)",
             -1.0, 1.0)
      .param(&Params::tip_across, "tip_across",
             "label-convention adapter: move the tip across the finger by this fraction of the "
             "7->8 distance, > 0 clockwise of 7->8 on screen for handedness < 0.5 (mirrored "
             "for the other hand)",
             -1.0, 1.0)
      .param(&Params::min_extension, "min_extension",
             "no tip unless |tip 8 - knuckle 5| >= this x |wrist 0 - knuckle 9| (the index "
             "points; 0 = any pose)",
             0.0, 2.0)
      .parallel()
      .example(
          "- id: tip_raw\n  type: mp_index_fingertip\n  inputs: { landmarks: hand.landmarks, "
          "region: roi.region }")
      .build();
}

void IndexFingertipNode::process(hf::ProcessContext& ctx) {
  const auto* h = ctx.get<hf::HandLandmarks>("landmarks");
  if (!h || h->presence < p_.min_presence) return;
  if (p_.min_extension > 0) {
    const auto& q = h->points;
    const double finger = std::hypot(q[8].x - q[5].x, q[8].y - q[5].y);
    const double palm = std::hypot(q[9].x - q[0].x, q[9].y - q[0].y);
    if (!(finger >= p_.min_extension * palm)) return;
  }
  const cv::Point2f p =
      adapt_tip({h->points[7].x, h->points[7].y}, {h->points[8].x, h->points[8].y},
                h->handedness < 0.5f, p_.tip_along, p_.tip_across);
  const auto* region = ctx.get<hf::ScreenQuad>("region");
  if (region) {
    const std::vector<cv::Point2f> poly(region->corners.begin(), region->corners.end());
    if (cv::pointPolygonTest(poly, p, false) < 0) return;
  } else if (p_.require_region) {
    return;
  }
  ctx.emit("tip", hf::Fingertip{p, h->presence, 1});
}

}  // namespace handflow::mp
