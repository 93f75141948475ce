// Counts every heap allocation made while the whole controller ticks (mocks, drivers, supervisor,
// haptic loop, VF², telemetry record) in Teleop, after init, on every thread (the executable's replaced
// global operator new, vf2/testing/allocation_counter.hpp).
#include "sim_rig.hpp"
#include "vf2/testing/allocation_counter.hpp"

using namespace sim_test;

TEST_CASE("The daemon's steady-state loop allocates nothing (10,000 ticks of Teleop)", "[sim][alloc]") {
  Rig r("alloc");
  r.to_teleop();
  // The grip moves in a slow circle so every path of the haptic loop and VF² is exercised.
  r.w->script = [&r](Nanoseconds now) {
    const double t = static_cast<double>(now) * 1e-9;
    r.w->board->falcon_mock().set_grip_position(Vec3(0.02 * std::cos(t), 0.02 * std::sin(t), 0.0));
    r.w->board->falcon_mock().set_buttons(0x1);
  };
  r.run_ms(200);
  vf2::testing::ProcessAllocationWindow window;
  for (int i = 0; i < 10'000; ++i) r.w->step_once();  // no telemetry drain here: that is the non-RT side
  const std::uint64_t allocations = window.close();
  REQUIRE(r.w->app->state() == SafetyState::Teleop);
  REQUIRE(r.w->app->stats().robot_commands > 9'000);
  REQUIRE(allocations == 0);
}
