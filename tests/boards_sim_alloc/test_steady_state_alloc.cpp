// Counts every heap allocation made while the whole controller ticks (mocks, drivers, supervisor,
// haptic loop, VF², telemetry record) in Teleop, after init.
#include <atomic>
#include <cstdlib>
#include <new>

#include "sim_rig.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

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
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 10'000; ++i) r.w->step_once();  // no telemetry drain here: that is the non-RT side
  g_counting = false;
  REQUIRE(r.w->app->state() == SafetyState::Teleop);
  REQUIRE(r.w->app->stats().robot_commands > 9'000);
  REQUIRE(g_allocations.load() == 0);
}
