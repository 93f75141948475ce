// The operator view's hook on the control thread (ViewPublisher::publish: the seqlock snapshot and the
// recorder's ring) allocates nothing either: the same 10,000 Teleop ticks with a view attached.
#include "sim_rig.hpp"
#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/testing/allocation_counter.hpp"

using namespace sim_test;

TEST_CASE("The control tick with the operator view attached allocates nothing (10,000 ticks of Teleop)", "[sim][alloc]") {
  Rig r("alloc_view");
  vf2::runtime::ViewPublisher view(33'333'333, 2048);
  r.w->app->set_view(&view);
  r.to_teleop();
  r.w->script = [&r](Nanoseconds now) {
    const double t = static_cast<double>(now) * 1e-9;
    r.w->board->falcon_mock().set_grip_position(Vec3(0.02 * std::cos(t), 0.02 * std::sin(t), 0.0));
    r.w->board->falcon_mock().set_buttons(0x1);
  };
  r.run_ms(200);
  const std::uint64_t before = view.published();
  vf2::testing::ProcessAllocationWindow window;
  for (int i = 0; i < 10'000; ++i) r.w->step_once();
  const std::uint64_t allocations = window.close();
  REQUIRE(r.w->app->state() == SafetyState::Teleop);
  REQUIRE(view.published() - before == 10'000);  // one snapshot per tick
  REQUIRE(view.recorded_pending() >= 300);        // and one for the recorder every 33 ms
  vf2::runtime::ViewSnapshot s;
  REQUIRE(view.latest(s));
  CHECK(s.state == static_cast<std::uint8_t>(SafetyState::Teleop));
  CHECK(s.capsule_count == 8);
  CHECK(s.frame_count == 13);
  REQUIRE(allocations == 0);
}
