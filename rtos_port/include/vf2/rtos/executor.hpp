#pragma once
// The periodic executor. A Task is what runs every period (`tick(now)`); two runners drive it:
//   - RealtimeRunner: its own real-time thread, absolute deadlines with
//     clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), used on the bridge PC and to measure latency;
//   - LockstepRunner: a vf2::hal::ManualClock that jumps to each release instead of sleeping, used by
//     the sim board and the tests (deterministic, faster than real time).
// Both feed the same DeadlineAccounting, so overruns, skipped releases, the wake-up latency histogram
// (like cyclictest's) and the per-task compute-time statistics (like PX4's perf counters) mean the
// same thing in both.
//
// Overrun policy (OverrunPolicy::kSkip is the default, and the one the 1 kHz haptic loop uses):
//   A cycle overruns when it finishes after its deadline, the next release (implicit deadline = one
//   period). kSkip then drops the releases it missed and resumes on the next release of the original
//   grid that is still in the future: the loop stays phase-locked to the grid, each tick sees the
//   freshest device input, and a missed release is counted (skipped_releases), never run late.
//   kCatchUp instead runs every missed release back to back (bounded by max_catch_up periods, beyond
//   which it re-aligns like kSkip and counts the rest as skipped).
//   Why skip for haptics: catching up runs a burst of ticks on the same stale cursor sample, and sends
//   the Falcon and the robot link a burst of force/commands compressed in time — a jolt the operator
//   feels — to "recover" simulated time nobody needs back; the virtual robot integrates with a fixed
//   dt, so one skipped tick just means it is 1 ms behind, and the safety supervisor sees the overrun
//   counter and enforces its budget. Catch-up is for loops whose every period must be accounted for
//   (an integrator of wall-clock time, a sampled log), not for a human-in-the-loop force loop.
#include <atomic>
#include <cstdint>
#include <memory>

#include "vf2/hal/clock.hpp"
#include "vf2/rtos/histogram.hpp"
#include "vf2/rtos/realtime.hpp"

namespace vf2::rtos {

using vf2::hal::Nanoseconds;

struct CycleCounters;

class Task {
 public:
  virtual ~Task() = default;
  // One period's work. `now` is the wake-up time on the runner's clock (CLOCK_MONOTONIC in real time;
  // the ManualClock, i.e. exactly the release time unless the previous cycle overran, in lockstep).
  // Must not block, allocate or lock in a real-time runner. Inside tick(), the runner's
  // accounting().release() is this cycle's release time (wake latency = now − release) and its
  // counters() are those of the cycles before this one — what the telemetry record wants.
  virtual void tick(Nanoseconds now) = 0;
  // Called by both runners on the runner's own thread immediately before every tick(), with the
  // counters of the cycles before this one (so an overrun of cycle k is seen at the start of k+1).
  // This is how a task learns its overruns: the same path on the real-time thread and in lockstep,
  // never a sample taken by another thread. Same rules as tick() (no block, no allocation).
  virtual void begin_cycle(const CycleCounters& before) noexcept { (void)before; }
};

enum class OverrunPolicy : std::uint8_t { kSkip, kCatchUp };
[[nodiscard]] const char* to_string(OverrunPolicy policy) noexcept;

struct ScheduleConfig {
  Nanoseconds period = vf2::hal::kNsPerMs;  // 1 kHz
  OverrunPolicy policy = OverrunPolicy::kSkip;
  std::uint32_t max_catch_up = 10;           // kCatchUp only: periods of backlog it will run through
  Nanoseconds histogram_bucket = 1000;       // 1 µs buckets, as cyclictest
  std::size_t histogram_buckets = 10'000;    // 10 ms range (10 periods at 1 kHz); beyond: overflow
};

struct CycleCounters {
  std::uint64_t cycles = 0;            // ticks run
  std::uint64_t overruns = 0;          // ticks that finished after their deadline (the next release)
  std::uint64_t skipped_releases = 0;  // releases never run (kSkip; kCatchUp past max_catch_up)
  std::uint64_t late_wakeups = 0;      // ticks that woke after their deadline (latency ≥ one period)
  Nanoseconds worst_overrun = 0;       // largest (end − deadline) of an overrun
};

struct ExecutorStats {
  CycleCounters counters;
  HistogramSummary wake_latency;  // wake − release
  HistogramSummary compute;       // end − wake, on the runner's clock
};

// The bookkeeping both runners share: pure arithmetic on timestamps (testable without any clock).
// One writer (the loop); counters and histograms may be read live from other threads.
class DeadlineAccounting {
 public:
  // Throws std::invalid_argument for a non-positive period (init time).
  DeadlineAccounting(const ScheduleConfig& config, Nanoseconds first_release);

  // Release time of the cycle about to run.
  [[nodiscard]] Nanoseconds release() const noexcept { return release_; }
  // The cycle released at release() woke at `wake` and finished at `end` (end ≥ wake ≥ release on a
  // monotonic clock). Records it, applies the overrun policy and returns the next release.
  Nanoseconds complete_cycle(Nanoseconds wake, Nanoseconds end) noexcept;
  // Writer only, before the first cycle: moves the first release (the real-time runner sets it from
  // inside its thread, once the real-time settings are applied).
  void set_first_release(Nanoseconds t) noexcept { release_ = t; }

  [[nodiscard]] CycleCounters counters() const noexcept;
  [[nodiscard]] ExecutorStats stats() const noexcept;
  [[nodiscard]] const Histogram& wake_latency() const noexcept { return wake_latency_; }
  [[nodiscard]] const Histogram& compute() const noexcept { return compute_; }
  [[nodiscard]] const ScheduleConfig& config() const noexcept { return config_; }

 private:
  static void bump(std::atomic<std::uint64_t>& c, std::uint64_t n) noexcept {
    c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
  ScheduleConfig config_;
  Nanoseconds release_;
  std::atomic<std::uint64_t> cycles_{0}, overruns_{0}, skipped_{0}, late_wakeups_{0};
  std::atomic<Nanoseconds> worst_overrun_{0};
  Histogram wake_latency_;
  Histogram compute_;
};

// Lockstep: time is a ManualClock. step() "sleeps" by setting the clock to the release (if it is in
// the future), calls tick(now), and accounts the cycle with the clock's reading after the tick — a
// task (or a cost model in the sim) that advances the clock inside tick() is seen as compute time, so
// overruns are reproduced deterministically. Host CPU time of each tick is measured separately
// (host_compute, CLOCK_MONOTONIC) for step-time reporting in the sim.
class LockstepRunner {
 public:
  // The first release is the clock's current time.
  LockstepRunner(Task& task, vf2::hal::ManualClock& clock, const ScheduleConfig& config = {});
  void step();
  void run(std::uint64_t cycles);
  [[nodiscard]] ExecutorStats stats() const noexcept { return accounting_.stats(); }
  [[nodiscard]] const DeadlineAccounting& accounting() const noexcept { return accounting_; }
  [[nodiscard]] HistogramSummary host_compute() const noexcept { return host_compute_.summary(); }

 private:
  Task& task_;
  vf2::hal::ManualClock& clock_;
  DeadlineAccounting accounting_;
  Histogram host_compute_;
};

struct RealtimeRunnerConfig {
  ScheduleConfig schedule;
  RtThreadConfig thread;
  // Phase of the release grid: < 0 = none (first release one period after the thread starts, like
  // cyclictest); ≥ 0 = releases at whole multiples of the period of CLOCK_MONOTONIC plus this offset
  // (puts several loops on one known grid, e.g. to stagger them). On this machine aligned and
  // unaligned grids measured the same within the noise (vf2bench loop --phase).
  Nanoseconds release_phase = -1;
  bool warn_if_degraded = true;  // print the single process-wide warning (warn_once_if_degraded)
};

// Real time: a dedicated RtThread runs  sleep_until(release) → tick(wake) → account  until stop().
// The first release is the next whole period after start().
class RealtimeRunner {
 public:
  RealtimeRunner(Task& task, const RealtimeRunnerConfig& config = {});
  ~RealtimeRunner();
  RealtimeRunner(const RealtimeRunner&) = delete;
  RealtimeRunner& operator=(const RealtimeRunner&) = delete;

  // Starts the thread and returns what real-time settings it got. Throws std::logic_error if running.
  RtReport start();
  // Asks the loop to stop after its current cycle and joins it. Idempotent.
  void stop();
  // start(), sleep `duration`, stop(); returns the final statistics.
  ExecutorStats run_for(Nanoseconds duration);

  [[nodiscard]] bool running() const noexcept { return thread_ != nullptr; }
  // Live while running (approximate), exact after stop(). Empty before the first start().
  [[nodiscard]] ExecutorStats stats() const noexcept;
  [[nodiscard]] const RtReport& report() const noexcept { return report_; }
  // The histograms and counters themselves (nullptr before the first start()).
  [[nodiscard]] const DeadlineAccounting* accounting() const noexcept { return accounting_.get(); }

 private:
  void loop();
  Task& task_;
  RealtimeRunnerConfig config_;
  std::atomic<bool> stop_requested_{false};
  std::unique_ptr<DeadlineAccounting> accounting_;
  std::unique_ptr<RtThread> thread_;
  RtReport report_;
};

}  // namespace vf2::rtos
