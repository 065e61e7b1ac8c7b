// Port type of the egocentric system's gestures (002_..., Sec. III-D): one swipe command.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "core/packet.hpp"

namespace hf {

// A detected swipe, emitted once on the frame it is recognised.
struct SwipeEvent {
  std::string direction;    // "left", "right", "up", "down" (image axes: up = towards y = 0)
  double time_s = 0;        // media time of the frame it was recognised on
  double duration_s = 0;    // from the first to the last fingertip sample of the motion
  double stroke_end_s = 0;  // media time the tip came to rest (time_s - this: the detector's wait)
  cv::Point2f start, end;   // fingertip positions (px)
  double displacement = 0;  // along the dominant axis, as a fraction of the region side
};

void to_json(nlohmann::json& j, const SwipeEvent& e);

}  // namespace hf

HF_DECLARE_TYPE(hf::SwipeEvent, "SwipeEvent")
