#pragma once
// The map configuration the field tests load the bridge scene into: bounds around the robot's reach, room
// for n points.
#include <cstddef>

#include "vf2/core/field/occupancy_map.hpp"

namespace vf2::testing {

inline field::MapConfig scene_map_config(std::size_t n) {
  field::MapConfig c;
  c.bounds_min = Vec3(-2.5, -2.5, -1.0);
  c.bounds_max = Vec3(2.5, 2.5, 2.5);
  c.max_points = n;
  return c;
}

}  // namespace vf2::testing
