#include "nodes/calib/calib_types.hpp"

namespace hf {

void to_json(nlohmann::json& j, const ChessboardCorners& c) {
  j = {{"name", c.name},
       {"stereo", c.stereo},
       {"found_left", c.found_left},
       {"found_right", c.found_right},
       {"corners", c.left.size()},
       {"reason", c.reason}};
}

}  // namespace hf
