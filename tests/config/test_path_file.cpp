// The PathFollow path file: the shipped example, and every malformation with its line.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/config/path_file.hpp"
#include "vf2/core/path.hpp"

using namespace vf2;
using namespace vf2::config;

namespace {
std::string first_error(std::string_view text) {
  Diagnostics d;
  REQUIRE_FALSE(parse_path_file(text, "p.path", d).has_value());
  REQUIRE_FALSE(d.errors.empty());
  return format(d.errors.front());
}
}  // namespace

TEST_CASE("The shipped I-beam raster path parses and loads into the follower", "[path][config]") {
  std::ifstream in(std::string(VF2_CONFIG_DIR) + "/paths/ibeam_web_raster.path");
  std::stringstream ss;
  ss << in.rdbuf();
  Diagnostics d;
  const auto p = parse_path_file(ss.str(), "ibeam_web_raster.path", d);
  INFO(d.to_string());
  REQUIRE(p.has_value());
  REQUIRE(p->waypoints.size() == 14);
  REQUIRE(p->speed.has_value());
  REQUIRE(*p->speed == Approx(0.035));
  REQUIRE((p->waypoints[0].position - Vec3(1.23, -0.3, 1.07)).norm() < 1e-12);
  REQUIRE(p->waypoints[0].stream_length == Approx(0.25));
  // Every waypoint on the default scene's 600 × 300 mm blasting area of the web, the nozzle normal to it.
  const scene::BridgeLayout layout;
  for (const auto& w : p->waypoints) {
    INFO("waypoint " << w.position.transpose());
    CHECK(w.position.x() == Approx(layout.beam_web_x).margin(1e-12));
    CHECK(std::abs(w.position.y() - layout.raster_center.y()) <= 0.3 + 1e-12);
    CHECK(std::abs(w.position.z() - layout.raster_center.z()) <= 0.15 + 1e-12);
  }
  PathFollower f;
  REQUIRE(f.load(p->waypoints.data(), p->waypoints.size()) == Status::Ok);
  REQUIRE(f.length() == Approx(7 * 0.6 + 6 * 0.05));
}

TEST_CASE("Path file errors name the line and what was expected", "[path][config][errors]") {
  REQUIRE(first_error("") == "p.path:1: empty path file: expected the header 'vf2-path 1'");
  REQUIRE(first_error("vf2-path 2\n") ==
          "p.path:1: 'vf2-path 2': expected the header 'vf2-path 1' (format and version) first");
  REQUIRE(first_error("vf2-path 1\n1 2 3 1 0 0\n") ==
          "p.path:2: '1 2 3 1 0 0': expected 7 numbers: x_mm y_mm z_mm nx ny nz stream_mm");
  REQUIRE(first_error("vf2-path 1\n# c\n1 2 3 0 0 0 250\n4 5 6 1 0 0 250\n") ==
          "p.path:3: '1 2 3 0 0 0 250': the direction (nx, ny, nz) must not be zero");
  REQUIRE(first_error("vf2-path 1\n1 2 3 1 0 0 50\n4 5 6 1 0 0 250\n") ==
          "p.path:2: '1 2 3 1 0 0 50': stream_mm must be within [100, 500] (the blast stream's effective range)");
  REQUIRE(first_error("vf2-path 1\n1 2 nan 1 0 0 250\n4 5 6 1 0 0 250\n") ==
          "p.path:2: '1 2 nan 1 0 0 250': expected 7 numbers: x_mm y_mm z_mm nx ny nz stream_mm");
  REQUIRE(first_error("vf2-path 1\nspeed_mm_s -5\n1 2 3 1 0 0 250\n4 5 6 1 0 0 250\n") ==
          "p.path:2: 'speed_mm_s -5': speed_mm_s takes one number in (0, 1000] mm/s");
  REQUIRE(first_error("vf2-path 1\n1 2 3 1 0 0 250\n") ==
          "p.path:3: a path needs at least 2 waypoints, found 1");
}
