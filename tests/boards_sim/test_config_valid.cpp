// config_valid from the real validation result (#15 point 5): an invalid configuration that reaches the
// control task — not validated, or a map swapped in that is not the grid the configuration was
// validated with — puts the supervisor in Fault, with every output off.
#include "sim_rig.hpp"

#include "vf2/core/scene/bridge_scene.hpp"

using namespace sim_test;

TEST_CASE("Sim: a configuration that did not pass validation faults at the first tick and never arms", "[sim][config]") {
  runtime::AppParams p = default_app_params();
  p.config_valid = false;
  Rig r("config_invalid", 5'000, p);
  r.run_ms(1);
  REQUIRE(r.w->app->state() == SafetyState::Fault);
  REQUIRE(r.w->app->gates().reason == SafetyReason::ConfigInvalid);
  REQUIRE(std::string(r.w->app->config_problem()) == "the configuration did not pass validation");
  r.run_ms(699);
  r.w->app->request(runtime::Request::Reset);
  r.run_ms(300);
  REQUIRE(r.w->app->state() == SafetyState::Fault);  // a reset cannot clear it
  REQUIRE_FALSE(r.w->app->gates().drive_enable);
  REQUIRE(r.w->app->stats().robot_commands == 0);
}

TEST_CASE("Sim: the default (nothing validated) is invalid", "[sim][config]") {
  REQUIRE_FALSE(runtime::AppParams{}.config_valid);
}

namespace {
std::unique_ptr<field::OccupancyMap> make_map(const field::MapConfig& mc, std::size_t points) {
  auto m = std::make_unique<field::OccupancyMap>(mc);
  REQUIRE(m->load(scene::default_bridge_cloud(points, 3)).status == Status::Ok);
  return m;
}
}  // namespace

TEST_CASE("Sim: a map swapped in mid-motion that is not the configured grid → Fault, the same grid runs on",
          "[sim][config]") {
  constexpr std::size_t kPoints = 5'000;
  runtime::AppParams p = default_app_params();
  p.check_map_grid = true;
  p.map_grid = field::MapConfig{};
  p.map_grid.max_points = kPoints + 16;  // the grid SimWorld builds its map with
  SECTION("the same grid (negative control)") {
    Rig r("map_swap_same", kPoints, p);
    r.to_teleop();
    auto next = make_map(p.map_grid, kPoints);
    REQUIRE(r.w->maps.publish(next));
    r.run_ms(50);
    REQUIRE(r.w->app->state() == SafetyState::Teleop);
    REQUIRE(std::string(r.w->app->config_problem()).empty());
  }
  SECTION("other bounds") {
    Rig r("map_swap_bounds", kPoints, p);
    r.to_teleop();
    field::MapConfig other = p.map_grid;
    other.bounds_max.x() = 2.5;
    auto next = make_map(other, kPoints);
    REQUIRE(r.w->maps.publish(next));
    r.run_ms(1);
    REQUIRE(r.w->app->state() == SafetyState::Fault);
    REQUIRE(r.w->app->gates().reason == SafetyReason::ConfigInvalid);
    REQUIRE(std::string(r.w->app->config_problem()) == "the map's grid or size differs from the configuration's [map]");
    REQUIRE_FALSE(r.w->app->gates().drive_enable);
  }
  SECTION("more points than the configuration's max_points") {
    runtime::AppParams small = p;
    small.map_grid.max_points = kPoints - 1;  // the map at start is already too big
    Rig r("map_too_big", kPoints, small);
    r.run_ms(1);
    REQUIRE(r.w->app->state() == SafetyState::Fault);
    REQUIRE(r.w->app->gates().reason == SafetyReason::ConfigInvalid);
  }
}
