// Port types shared by several systems: a fingertip (what the classical chain of the egocentric
// system and the MediaPipe landmark plugin both produce) and 21 hand landmarks.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/packet.hpp"

namespace hf {

// One fingertip in image pixels. An absent tip travels as an empty packet, not as a flag.
struct Fingertip {
  cv::Point2f point;
  float confidence = 1.0f;  // 0..1; the classical chain reports 1
  int finger = 1;           // 0 thumb, 1 index, 2 middle, 3 ring, 4 little
};

// MediaPipe's 21 keypoints (0 wrist, 4 thumb tip, 8 index tip, 12 middle tip, 16 ring tip,
// 20 little tip), in image pixels; z is relative depth in the model's units.
struct HandLandmarks {
  std::array<cv::Point3f, 21> points{};
  float presence = 0;       // 0..1
  float handedness = 0.5f;  // probability of a right hand
};

// Every hand a multi-hand landmark node found in a frame (best first); none = an empty packet.
struct HandLandmarksList {
  std::vector<HandLandmarks> hands;
};

// Hand bounding boxes in image pixels (a detector's, or a dataset's labelled boxes).
struct HandBoxes {
  std::vector<cv::Rect> boxes;
};

// The fingers one hand holds out: extended[0] thumb .. [4] little; count = how many are set.
struct FingerCount {
  cv::Rect box;  // the hand in image pixels
  int count = 0;
  std::array<bool, 5> extended{};
  std::vector<cv::Point2f> tips;  // the extended fingers' tips (the overlay's marks)
};

// Every counted hand of a frame; a frame without a hand is an empty packet, not a count of 0.
struct FingerCounts {
  std::vector<FingerCount> hands;
};

void to_json(nlohmann::json& j, const Fingertip& f);
void to_json(nlohmann::json& j, const HandLandmarks& h);
void to_json(nlohmann::json& j, const HandLandmarksList& h);
void to_json(nlohmann::json& j, const HandBoxes& b);
void to_json(nlohmann::json& j, const FingerCounts& c);

}  // namespace hf

HF_DECLARE_TYPE(hf::Fingertip, "Fingertip")
HF_DECLARE_TYPE(hf::HandLandmarks, "HandLandmarks")
HF_DECLARE_TYPE(hf::HandLandmarksList, "HandLandmarksList")
HF_DECLARE_TYPE(hf::HandBoxes, "HandBoxes")
HF_DECLARE_TYPE(hf::FingerCounts, "FingerCounts")
