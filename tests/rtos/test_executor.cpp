// The periodic executor: deadline accounting in lockstep (hand-worked timelines for both overrun
// policies, with an injected slow task), compute-time statistics, and a ~200 ms real-time smoke run.
#include <catch2/catch.hpp>

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "vf2/hal/clock.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/monotonic_clock.hpp"

using vf2::hal::ManualClock;
using vf2::hal::Nanoseconds;
using namespace vf2::rtos;

namespace {
constexpr Nanoseconds kMs = 1'000'000;
constexpr Nanoseconds kUs = 1'000;

// Records when it ran; at chosen ticks it "computes" for a chosen time by advancing the lockstep clock.
class ScriptedTask final : public Task {
 public:
  explicit ScriptedTask(ManualClock& clock) : clock_(clock) {}
  void tick(Nanoseconds now) override {
    const auto index = times.size();
    times.push_back(now);
    if (index < cost.size()) clock_.advance(cost[index]);
  }
  std::vector<Nanoseconds> times;
  std::vector<Nanoseconds> cost;  // per tick index; missing = 0

 private:
  ManualClock& clock_;
};
}  // namespace

TEST_CASE("Lockstep: a task that fits runs exactly on the period grid, with zero latency", "[rtos][executor]") {
  ManualClock clock(5 * kMs);
  ScriptedTask task(clock);
  LockstepRunner runner(task, clock);  // 1 kHz, skip
  runner.run(1000);
  REQUIRE(task.times.size() == 1000);
  for (std::size_t k = 0; k < task.times.size(); ++k) REQUIRE(task.times[k] == 5 * kMs + static_cast<Nanoseconds>(k) * kMs);
  const auto st = runner.stats();
  CHECK(st.counters.cycles == 1000);
  CHECK(st.counters.overruns == 0);
  CHECK(st.counters.skipped_releases == 0);
  CHECK(st.wake_latency.max == 0);
  CHECK(st.compute.max == 0);
  CHECK(runner.host_compute().count == 1000);
}

TEST_CASE("Lockstep, skip policy: a 2.5 ms tick overruns once and skips the two releases it missed",
          "[rtos][executor]") {
  ManualClock clock(0);
  ScriptedTask task(clock);
  task.cost.assign(20, 0);
  task.cost[10] = 2500 * kUs;  // released at 10 ms, ends at 12.5 ms; its deadline was 11 ms
  LockstepRunner runner(task, clock, ScheduleConfig{kMs, OverrunPolicy::kSkip});
  runner.run(15);
  // Ticks 0..10 at 0..10 ms; releases 11 and 12 ms are skipped; the grid resumes at 13 ms.
  const std::vector<Nanoseconds> expected{0,       1 * kMs,  2 * kMs,  3 * kMs,  4 * kMs,
                                          5 * kMs, 6 * kMs,  7 * kMs,  8 * kMs,  9 * kMs,
                                          10 * kMs, 13 * kMs, 14 * kMs, 15 * kMs, 16 * kMs};
  CHECK(task.times == expected);
  const auto st = runner.stats();
  CHECK(st.counters.cycles == 15);
  CHECK(st.counters.overruns == 1);
  CHECK(st.counters.skipped_releases == 2);
  CHECK(st.counters.late_wakeups == 0);
  CHECK(st.counters.worst_overrun == 1500 * kUs);
  CHECK(st.wake_latency.max == 0);  // skip never runs a release late
  CHECK(st.compute.max == 2500 * kUs);
}

TEST_CASE("Lockstep, catch-up policy: the missed releases run late, back to back", "[rtos][executor]") {
  ManualClock clock(0);
  ScriptedTask task(clock);
  task.cost.assign(20, 0);
  task.cost[10] = 2500 * kUs;
  LockstepRunner runner(task, clock, ScheduleConfig{kMs, OverrunPolicy::kCatchUp});
  runner.run(15);
  // Release 11 ms runs at 12.5 ms (deadline 12 ms: also an overrun, 0.5 ms late), release 12 ms runs
  // at 12.5 ms and finishes in time; the grid is back at 13 ms.
  CHECK(task.times[10] == 10 * kMs);
  CHECK(task.times[11] == 12500 * kUs);
  CHECK(task.times[12] == 12500 * kUs);
  CHECK(task.times[13] == 13 * kMs);
  CHECK(task.times[14] == 14 * kMs);
  const auto st = runner.stats();
  CHECK(st.counters.overruns == 2);
  CHECK(st.counters.skipped_releases == 0);
  CHECK(st.counters.late_wakeups == 1);  // release 11 woke at 12.5 ms, past its deadline of 12 ms
  CHECK(st.wake_latency.max == 1500 * kUs);
}

TEST_CASE("Lockstep, catch-up policy: a backlog beyond max_catch_up re-aligns and counts the rest skipped",
          "[rtos][executor]") {
  ManualClock clock(0);
  ScriptedTask task(clock);
  task.cost.assign(5, 0);
  task.cost[2] = 20 * kMs;  // released at 2 ms, ends at 22 ms: 19 whole periods past its 3 ms deadline
  ScheduleConfig config{kMs, OverrunPolicy::kCatchUp};
  config.max_catch_up = 10;
  LockstepRunner runner(task, clock, config);
  runner.run(5);
  CHECK(task.times[2] == 2 * kMs);
  CHECK(task.times[3] == 22 * kMs);  // the 22 ms release is due right away; 3..21 ms are dropped
  CHECK(task.times[4] == 23 * kMs);
  const auto st = runner.stats();
  CHECK(st.counters.overruns == 1);
  CHECK(st.counters.skipped_releases == 19);
}

TEST_CASE("Lockstep: finishing exactly at the deadline is not an overrun", "[rtos][executor]") {
  ManualClock clock(0);
  ScriptedTask task(clock);
  task.cost = {kMs, kMs, 0};
  LockstepRunner runner(task, clock);
  runner.run(3);
  CHECK(task.times == std::vector<Nanoseconds>{0, kMs, 2 * kMs});
  CHECK(runner.stats().counters.overruns == 0);
  CHECK(runner.stats().counters.skipped_releases == 0);
}

TEST_CASE("Lockstep: per-task compute statistics like PX4 perf counters", "[rtos][executor]") {
  ManualClock clock(0);
  ScriptedTask task(clock);
  // 100 ticks costing 10, 20, ..., 1000 µs.
  for (int i = 1; i <= 100; ++i) task.cost.push_back(i * 10 * kUs);
  LockstepRunner runner(task, clock);
  runner.run(100);
  const auto c = runner.stats().compute;
  CHECK(c.count == 100);
  CHECK(c.min == 10 * kUs);
  CHECK(c.max == 1000 * kUs);
  CHECK(c.mean == Approx(505.0 * kUs));
  CHECK(c.p50 == 500 * kUs);   // rank 50
  CHECK(c.p99 == 990 * kUs);   // rank 99
  CHECK(c.p999 == 1000 * kUs); // rank ⌈99.9⌉ = 100
  CHECK(runner.stats().counters.overruns == 0);  // 1000 µs = exactly the period
}

TEST_CASE("DeadlineAccounting on raw timestamps, and a non-positive period refused", "[rtos][executor]") {
  DeadlineAccounting acc(ScheduleConfig{kMs, OverrunPolicy::kSkip}, 100 * kMs);
  CHECK(acc.release() == 100 * kMs);
  // Woke 30 µs late, computed 200 µs.
  CHECK(acc.complete_cycle(100 * kMs + 30 * kUs, 100 * kMs + 230 * kUs) == 101 * kMs);
  // Woke 1.2 ms late (a late wake-up, already past the deadline), finished at 102.3 ms.
  CHECK(acc.complete_cycle(102200 * kUs, 102300 * kUs) == 103 * kMs);
  const auto c = acc.counters();
  CHECK(c.cycles == 2);
  CHECK(c.late_wakeups == 1);
  CHECK(c.overruns == 1);
  CHECK(c.skipped_releases == 1);  // 102 ms
  CHECK(acc.wake_latency().summary().max == 1200 * kUs);
  ScheduleConfig bad;
  bad.period = 0;
  CHECK_THROWS_AS(DeadlineAccounting(bad, 0), std::invalid_argument);
  ManualClock clock;
  ScriptedTask task(clock);
  CHECK_THROWS_WITH(LockstepRunner(task, clock, bad), Catch::Contains("period must be positive"));
}

namespace {
class SmokeTask final : public Task {
 public:
  void tick(Nanoseconds now) override {
    if (now <= last) ++non_increasing;
    last = now;
    int policy = 0;
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    ran_fifo = policy == SCHED_FIFO;
    ticks.fetch_add(1, std::memory_order_relaxed);
  }
  Nanoseconds last = 0;
  int non_increasing = 0;
  bool ran_fifo = false;
  std::atomic<std::uint64_t> ticks{0};
};
}  // namespace

TEST_CASE("RealtimeRunner smoke run of 200 ms at 1 kHz", "[rtos][executor][realtime]") {
  SmokeTask task;
  RealtimeRunnerConfig config;
  // No mlockall in the test process: under the sanitizers it would try to lock their huge shadow maps.
  config.thread.lock_memory = false;
  config.warn_if_degraded = false;
  RealtimeRunner runner(task, config);
  const auto stats = runner.run_for(200 * kMs);
  const auto& report = runner.report();
  CHECK_FALSE(runner.running());
  CHECK(report.priority_requested == 80);
  CHECK(report.fifo_granted == task.ran_fifo);  // the report tells the truth about the thread
  CHECK(stats.counters.cycles == task.ticks.load());
  CHECK(stats.wake_latency.count == stats.counters.cycles);
  CHECK(task.non_increasing == 0);
  // Sanity only (a shared machine): a 200 ms run at 1 kHz ran some ticks, and not many more than the
  // grid allows (the loop finishes the cycle it is in when stop() is called).
  CHECK(stats.counters.cycles > 20);
  CHECK(stats.counters.cycles + stats.counters.skipped_releases <= 230);
  CHECK(stats.wake_latency.min >= 0);
  WARN("real-time smoke: " << report.describe() << "; " << stats.counters.cycles << " cycles, wake latency p99 "
                           << stats.wake_latency.p99 / 1000 << " us, max " << stats.wake_latency.max / 1000
                           << " us, overruns " << stats.counters.overruns);
  // A stopped runner can run again.
  const auto again = runner.run_for(20 * kMs);
  CHECK(again.counters.cycles > 0);
  CHECK_THROWS_AS([&] { runner.start(); runner.start(); }(), std::logic_error);
  runner.stop();

  // A phased grid: every release (skipped ones included) sits at whole milliseconds + 250 µs.
  config.release_phase = 250 * kUs;
  RealtimeRunner phased(task, config);
  phased.run_for(20 * kMs);
  REQUIRE(phased.accounting() != nullptr);
  CHECK(phased.accounting()->release() % kMs == 250 * kUs);
}

namespace {
// Every 25th tick busy-waits 2.5 ms: whatever the machine's load, such a tick ends more than one
// period after its release, so it must be counted as an overrun that skipped at least one release.
class SometimesSlowTask final : public Task {
 public:
  void tick(Nanoseconds now) override {
    if (++ticks % 25 == 0) {
      ++slow_ticks;
      while (monotonic_now() < now + 2'500'000) {
      }
    }
  }
  std::uint64_t ticks = 0;
  std::uint64_t slow_ticks = 0;
};
}  // namespace

TEST_CASE("RealtimeRunner counts every injected 2.5 ms tick as an overrun (skip policy)", "[rtos][executor][realtime]") {
  SometimesSlowTask task;
  RealtimeRunnerConfig config;
  config.thread.lock_memory = false;
  config.warn_if_degraded = false;
  RealtimeRunner runner(task, config);
  const auto stats = runner.run_for(150 * kMs);
  REQUIRE(task.slow_ticks >= 1);
  CHECK(stats.counters.cycles == task.ticks);
  CHECK(stats.counters.overruns >= task.slow_ticks);
  CHECK(stats.counters.skipped_releases >= 2 * task.slow_ticks);  // 2.5 ms from its release: ≥ 2 releases missed
  CHECK(stats.counters.worst_overrun >= 1'500'000);
  CHECK(stats.compute.max >= 2'500'000);
  CHECK(stats.wake_latency.count == stats.counters.cycles);
}
