// The safety node's enable switch (#15 point 6) and the development override's blast lock-out, through
// the real SafetyIoNode driver and its mock.
#include "sim_rig.hpp"

using namespace sim_test;

namespace {
runtime::AppParams with_switch(bool used) {
  runtime::AppParams p = default_app_params();
  p.enable_switch_used = used;
  return p;
}
}  // namespace

TEST_CASE("Sim: with the enable switch wired, Teleop needs it held AND the Falcon's button, releasing it holds",
          "[sim][enable]") {
  Rig r("enable_switch", 5'000, with_switch(true));
  r.w->board->safety_node().set_enable_switch(false);
  r.run_ms(700);
  r.w->app->request(runtime::Request::Reset);
  REQUIRE(r.run_until(SafetyState::Ready, 500));
  r.w->app->request(runtime::Request::Teleop);
  r.run_ms(50);
  REQUIRE(r.w->app->state() == SafetyState::Ready);  // Falcon button held, switch not: refused
  r.w->board->safety_node().set_enable_switch(true);
  r.run_ms(30);  // the next TPDO carries it
  r.w->app->request(runtime::Request::Teleop);
  REQUIRE(r.run_until(SafetyState::Teleop, 50));
  REQUIRE(r.w->app->gates().blast_valve);
  r.w->board->safety_node().set_enable_switch(false);
  REQUIRE(r.run_until(SafetyState::Hold, 50));
  REQUIRE(r.w->app->gates().reason == SafetyReason::EnableReleased);
  REQUIRE_FALSE(r.w->app->gates().blast_valve);
  r.run_ms(1);  // the driver applies this tick's request at its next poll
  REQUIRE_FALSE(r.w->board->safety().commanded_outputs().blast_valve_enable);
}

TEST_CASE("Sim: with the enable switch marked not wired, the Falcon's button alone is the dead-man", "[sim][enable]") {
  Rig r("enable_switch_unused", 5'000, with_switch(false));
  r.w->board->safety_node().set_enable_switch(false);
  r.to_teleop();
  r.run_ms(100);
  REQUIRE(r.w->app->state() == SafetyState::Teleop);
}

TEST_CASE("Sim: blast_valve_allowed = false (the development override) keeps the valve output off in Teleop",
          "[sim][dev]") {
  runtime::AppParams p = default_app_params();
  p.blast_valve_allowed = false;
  Rig r("no_blast", 5'000, p);
  r.to_teleop();
  r.run_ms(50);
  REQUIRE(r.w->app->gates().blast_valve);  // the supervisor would allow it …
  REQUIRE_FALSE(r.w->board->safety().commanded_outputs().blast_valve_enable);  // … the output stays off
  REQUIRE(r.w->board->safety().commanded_outputs().drive_enable);
  REQUIRE(r.w->app->stats().robot_commands > 0);
}
