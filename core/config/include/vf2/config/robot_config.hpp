#pragma once
// [robot]: the kinematic chain, joints, limits, speeds, dynamics and base transform.
// Thesis units at the edge (labelled _mm, _deg), SI inside the RobotModel.
#include "vf2/config/reader.hpp"
#include "vf2/core/robot_model.hpp"

namespace vf2::config {

// Reads [robot]; an absent section yields the thesis model (Table 3.1). Diagnostics go to s.
[[nodiscard]] RobotModel read_robot(Section& s);

}  // namespace vf2::config
