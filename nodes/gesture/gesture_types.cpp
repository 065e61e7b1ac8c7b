#include "nodes/gesture/gesture_types.hpp"

namespace hf {

void to_json(nlohmann::json& j, const SwipeEvent& e) {
  j = {{"direction", e.direction},      {"time_s", e.time_s},
       {"duration_s", e.duration_s},    {"start", {e.start.x, e.start.y}},
       {"end", {e.end.x, e.end.y}},     {"displacement", e.displacement},
       {"stroke_end_s", e.stroke_end_s}};
}

}  // namespace hf
