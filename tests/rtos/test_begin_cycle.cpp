// Task::begin_cycle (#15 point 4): both runners hand the task the counters of the cycles before each
// tick, on the runner's own thread, immediately before tick() — the one way overruns reach the
// control task on the sim board (lockstep) and on the bridge PC (real time).
#include <catch2/catch.hpp>

#include <chrono>
#include <functional>
#include <set>
#include <thread>
#include <vector>

#include "vf2/rtos/executor.hpp"

using namespace vf2::rtos;
using vf2::hal::ManualClock;

namespace {
constexpr Nanoseconds kMs = 1'000'000;

class CountingTask final : public Task {
 public:
  void begin_cycle(const CycleCounters& before) noexcept override {
    seen_before.push_back(before.overruns);
    cycles_before.push_back(before.cycles);
    begin_thread.push_back(std::this_thread::get_id());
    pending = true;
  }
  void tick(Nanoseconds) override {
    paired.push_back(pending);  // begin_cycle ran for this very tick
    pending = false;
    tick_thread.push_back(std::this_thread::get_id());
    const std::size_t k = tick_thread.size() - 1;
    if (slow.count(k) != 0) slow_down();
  }
  std::function<void()> slow_down;
  std::set<std::size_t> slow;  // tick indices that overrun
  std::vector<std::uint64_t> seen_before, cycles_before;
  std::vector<bool> paired;
  std::vector<std::thread::id> begin_thread, tick_thread;
  bool pending = false;
};
}  // namespace

TEST_CASE("Lockstep runner: begin_cycle before every tick with the overruns of the cycles before it",
          "[rtos][executor][overrun]") {
  ManualClock clock(0);
  CountingTask task;
  task.slow = {3, 4, 9};
  task.slow_down = [&] { clock.advance(3 * kMs / 2); };
  LockstepRunner runner(task, clock);
  runner.run(12);
  REQUIRE(task.paired == std::vector<bool>(12, true));
  // Overruns in ticks 3, 4 and 9 are seen from ticks 4, 5 and 10 on.
  REQUIRE(task.seen_before == std::vector<std::uint64_t>{0, 0, 0, 0, 1, 2, 2, 2, 2, 2, 3, 3});
  for (std::size_t k = 0; k < 12; ++k) REQUIRE(task.cycles_before[k] == k);
  REQUIRE(runner.stats().counters.overruns == 3);
}

TEST_CASE("Real-time runner: begin_cycle on the real-time thread before every tick, overruns seen the next tick",
          "[rtos][executor][overrun]") {
  CountingTask task;
  task.slow = {5, 6};
  task.slow_down = [] { std::this_thread::sleep_for(std::chrono::microseconds(2500)); };  // > 2 periods
  RealtimeRunnerConfig rc;
  rc.warn_if_degraded = false;
  RealtimeRunner runner(task, rc);
  (void)runner.start();
  while (runner.stats().counters.cycles < 40) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  runner.stop();
  const std::size_t n = task.tick_thread.size();
  REQUIRE(n >= 40);
  REQUIRE(task.seen_before.size() == n);
  for (std::size_t k = 0; k < n; ++k) {
    REQUIRE(task.paired[k]);
    REQUIRE(task.begin_thread[k] == task.tick_thread[k]);
    REQUIRE(task.tick_thread[k] != std::this_thread::get_id());
    REQUIRE(task.cycles_before[k] == k);
    if (k > 0) REQUIRE(task.seen_before[k] >= task.seen_before[k - 1]);
  }
  // Ticks 5 and 6 certainly overran (2.5 ms against a 1 ms period); a loaded machine may add others.
  REQUIRE(task.seen_before[6] >= task.seen_before[5] + 1);
  REQUIRE(task.seen_before[7] >= task.seen_before[5] + 2);
  REQUIRE(task.seen_before[n - 1] <= runner.stats().counters.overruns);
}
