// The overrun budget (#15 point 4): a sliding one-second window that no burst can slip through, fed by
// the runner itself before every tick (Task::begin_cycle), the same way on both boards.
#include "sim_rig.hpp"

#include "vf2/runtime/overrun_window.hpp"

using namespace sim_test;
using runtime::OverrunWindow;

namespace {
constexpr Nanoseconds kSec = hal::kNsPerSec;
}  // namespace

TEST_CASE("Overrun window: a burst of budget + 1 at every offset of a second is caught in the tick it is seen",
          "[overrun][window]") {
  constexpr std::uint32_t kBudget = 10;
  for (int offset = 0; offset < 1000; ++offset) {  // ms after a whole second, incl. 999 (the last tick before)
    OverrunWindow w(kBudget);
    const Nanoseconds burst_at = 3 * kSec + offset * kMs;
    std::uint64_t count = 0;
    for (Nanoseconds t = 0; t < burst_at; t += kMs) {
      w.observe(t, count);
      REQUIRE_FALSE(w.exceeded(t));
    }
    count += kBudget + 1;  // reported at once (a main thread sampling late would do this)
    w.observe(burst_at, count);
    INFO("offset " << offset << " ms");
    REQUIRE(w.exceeded(burst_at));
    // It holds for the rest of that second, and only then expires.
    w.observe(burst_at + kSec - kMs, count);
    REQUIRE(w.exceeded(burst_at + kSec - kMs));
    w.observe(burst_at + kSec, count);
    REQUIRE_FALSE(w.exceeded(burst_at + kSec));
  }
}

TEST_CASE("Overrun window: one overrun per tick across a whole-second boundary is caught at the eleventh",
          "[overrun][window]") {
  constexpr std::uint32_t kBudget = 10;
  for (int start = 990; start <= 1000; ++start) {  // the run of 11 straddles t = 1 s at every split
    OverrunWindow w(kBudget);
    std::uint64_t count = 0;
    for (int k = 0; k <= static_cast<int>(kBudget); ++k) {
      const Nanoseconds t = (start + k) * kMs;
      w.observe(t, ++count);
      INFO("start " << start << " ms, overrun " << count);
      REQUIRE(w.exceeded(t) == (count == kBudget + 1));
    }
  }
}

TEST_CASE("Overrun window, negative controls: the budget itself, or more spread over more than a second, never stop",
          "[overrun][window]") {
  constexpr std::uint32_t kBudget = 10;
  OverrunWindow exact(kBudget);
  exact.observe(2 * kSec, kBudget);  // exactly the budget at once
  REQUIRE_FALSE(exact.exceeded(2 * kSec));
  OverrunWindow spread(kBudget);
  std::uint64_t count = 0;
  for (Nanoseconds t = 0; t < 10 * kSec; t += kMs) {
    if (t % (101 * kMs) == 0) ++count;  // 10 per 1.01 s: never 11 within one second
    spread.observe(t, count);
    REQUIRE_FALSE(spread.exceeded(t));
  }
  REQUIRE(count == 100);
  OverrunWindow zero(0);  // budget 0: the first overrun stops
  zero.observe(5 * kMs, 1);
  REQUIRE(zero.exceeded(5 * kMs));
}

TEST_CASE("Sim: 30 overruns reported at t = 3.000 s (a fixed window's rollover) stop the robot in that tick",
          "[sim][overrun]") {
  Rig r("overrun_rollover");
  r.to_teleop();
  while (r.now() < 3 * kSec - kMs) r.run_ms(1);
  REQUIRE(r.now() == 3 * kSec - kMs);
  REQUIRE(r.w->app->state() == SafetyState::Teleop);
  // A burst injected on top of the runner's own count from the tick at 3.000 s on (as tools/vf2hil does).
  r.w->app->set_overruns(r.w->runner().stats().counters.overruns + 30);
  r.run_ms(1);
  REQUIRE(r.now() == 3 * kSec);
  CHECK(r.w->app->overruns() == 30);
  REQUIRE(r.w->app->state() == SafetyState::Stopping);
  REQUIRE(r.w->app->gates().reason == SafetyReason::OverrunBudget);
  REQUIRE_FALSE(r.w->app->gates().blast_valve);
  REQUIRE(r.run_until(SafetyState::Fault, 2000));
}

namespace {
// Real overruns: the sim's tick "computes" 1.5 periods (the lockstep clock advanced inside the tick),
// counted by the runner and handed to the control task before the next tick.
void slow_ticks(Rig& r, int n) {
  int left = n;
  auto base = r.w->script;
  r.w->script = [&r, base, left](Nanoseconds now) mutable {
    base(now);
    if (left > 0) {
      --left;
      r.w->clock.advance(3 * kMs / 2);
    }
  };
}
}  // namespace

TEST_CASE("Sim: budget + 1 real overruns in a row stop the robot within 2 ticks of the last, the budget itself does not",
          "[sim][overrun]") {
  const std::uint32_t budget = default_app_params().overrun_budget;
  SECTION("budget + 1") {
    Rig r("overrun_real");
    r.to_teleop();
    const std::uint64_t before = r.w->runner().stats().counters.overruns;
    slow_ticks(r, static_cast<int>(budget) + 1);
    r.run_ms(static_cast<int>(budget) + 1);  // the slow ticks; the last overrun is counted after it
    REQUIRE(r.w->runner().stats().counters.overruns - before == budget + 1);
    REQUIRE(r.w->app->state() == SafetyState::Teleop);  // not yet seen: it reaches the task at its next tick
    r.run_ms(1);
    REQUIRE(r.w->app->state() == SafetyState::Stopping);
    REQUIRE(r.w->app->gates().reason == SafetyReason::OverrunBudget);
  }
  SECTION("negative control: exactly the budget") {
    Rig r("overrun_real_budget");
    r.to_teleop();
    slow_ticks(r, static_cast<int>(budget));
    r.run_ms(static_cast<int>(budget) + 50);
    REQUIRE(r.w->app->state() == SafetyState::Teleop);
  }
}
