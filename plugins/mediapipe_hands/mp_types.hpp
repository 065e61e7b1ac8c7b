// Port types of the MediaPipe hands plugin: the palm detector's hand rectangles and the crop a
// landmark node used. Landmarks themselves travel as the shared hf::HandLandmarks
// (nodes/types/hand_types.hpp), fingertips as hf::Fingertip.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "core/packet.hpp"
#include "plugins/mediapipe_hands/hand_geometry.hpp"

namespace handflow::mp {

// One palm in image pixels: the hand rectangle to crop for the landmark model, the palm box,
// its 7 keypoints (0 wrist, 2 middle finger MCP) and the detector's score (0..1).
struct PalmDetection {
  HandRect rect;
  cv::Rect2f box;
  std::array<cv::Point2f, 7> keypoints{};
  float score = 0;
};

// Every palm of a frame, best score first.
struct PalmDetections {
  std::vector<PalmDetection> palms;
  cv::Size image_size;
};

inline void to_json(nlohmann::json& j, const HandRect& r) {
  j = {{"cx", r.center.x},
       {"cy", r.center.y},
       {"width", r.width},
       {"height", r.height},
       {"rotation", r.rotation}};
}

inline void to_json(nlohmann::json& j, const PalmDetections& d) {
  j = nlohmann::json::array();
  for (const PalmDetection& p : d.palms) {
    nlohmann::json kp = nlohmann::json::array();
    for (const auto& k : p.keypoints) kp.push_back({k.x, k.y});
    j.push_back({{"rect", nlohmann::json(p.rect)},
                 {"box", {p.box.x, p.box.y, p.box.width, p.box.height}},
                 {"keypoints", kp},
                 {"score", p.score}});
  }
}

}  // namespace handflow::mp

HF_DECLARE_TYPE(handflow::mp::PalmDetections, "MpPalmDetections")
HF_DECLARE_TYPE(handflow::mp::HandRect, "MpHandRect")
