#pragma once
// The PathFollow path file (§3.7.2.2): a pre-planned blasting path as plain text, one waypoint per line.
//
//   # comments and blank lines are ignored
//   vf2-path 1                                  first non-comment line: format and version
//   speed_mm_s 35                               optional: the constant speed (default: the daemon's)
//   # x_mm  y_mm  z_mm   nx  ny  nz   stream_mm
//   1050   -300  1650    1   0   0    250
//   1050    300  1650    1   0   0    250
//
// Positions are the blasting spot's targets on the surface in the robot base frame (mm); (nx, ny, nz)
// the stream direction into the surface (any non-zero length, normalised); stream_mm the desired
// blast-stream length J7 (100–500 mm). At least 2 and at most kMaxWaypoints waypoints.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vf2/config/reader.hpp"
#include "vf2/core/path.hpp"

namespace vf2::config {

struct PathFile {
  std::vector<Waypoint> waypoints;  // SI
  std::optional<double> speed;      // m/s, when the file sets one
};

// Parses a path file; every problem is a Diagnostic naming the file, the line and what was expected.
[[nodiscard]] std::optional<PathFile> parse_path_file(std::string_view text, const std::string& file, Diagnostics& diag);

}  // namespace vf2::config
