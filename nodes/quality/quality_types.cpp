#include "nodes/quality/quality_types.hpp"

namespace hf {

void to_json(nlohmann::json& j, const FrameQuality& q) {
  j = {{"gate", q.gate},
       {"score", q.score},
       {"threshold", q.threshold},
       {"accepted", q.accepted},
       {"reason", q.reason}};
}

}  // namespace hf
