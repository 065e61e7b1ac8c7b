// Port type of the frame-quality gates of the egocentric system (002_..., Sec. II-A "Cleaning").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/packet.hpp"

namespace hf {

// One gate's verdict on one frame.
struct FrameQuality {
  std::string gate;      // "blur", "noise"
  double score = 0;      // the measured value
  double threshold = 0;  // the limit it was compared with
  bool accepted = true;
  std::string reason;  // why rejected ("" when accepted)
};

void to_json(nlohmann::json& j, const FrameQuality& q);

}  // namespace hf

HF_DECLARE_TYPE(hf::FrameQuality, "FrameQuality")
