#include "vf2/rtos/executor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "vf2/rtos/monotonic_clock.hpp"

namespace vf2::rtos {

const char* to_string(OverrunPolicy policy) noexcept {
  switch (policy) {
    case OverrunPolicy::kSkip: return "skip";
    case OverrunPolicy::kCatchUp: return "catch-up";
  }
  return "unknown";
}

namespace {
const ScheduleConfig& checked(const ScheduleConfig& config) {
  if (config.period <= 0)
    throw std::invalid_argument("vf2::rtos executor: period must be positive, got " + std::to_string(config.period) +
                                " ns");
  return config;
}
}  // namespace

DeadlineAccounting::DeadlineAccounting(const ScheduleConfig& config, Nanoseconds first_release)
    : config_(checked(config)),
      release_(first_release),
      wake_latency_(config.histogram_bucket, config.histogram_buckets),
      compute_(config.histogram_bucket, config.histogram_buckets) {}

Nanoseconds DeadlineAccounting::complete_cycle(Nanoseconds wake, Nanoseconds end) noexcept {
  const Nanoseconds period = config_.period;
  const Nanoseconds deadline = release_ + period;
  wake_latency_.record(wake - release_);
  compute_.record(end - wake);
  bump(cycles_, 1);
  if (wake >= deadline) bump(late_wakeups_, 1);

  Nanoseconds next = deadline;
  if (end > deadline) {
    bump(overruns_, 1);
    if (end - deadline > worst_overrun_.load(std::memory_order_relaxed))
      worst_overrun_.store(end - deadline, std::memory_order_relaxed);
    // Number of whole periods past the deadline at which the cycle finished.
    const Nanoseconds periods_behind = (end - deadline) / period;
    const bool realign = config_.policy == OverrunPolicy::kSkip ||
                         periods_behind > static_cast<Nanoseconds>(config_.max_catch_up);
    if (realign) {
      // First release of the original grid at or after `end`: release + m·period, m = ⌈(end − release)/period⌉.
      const Nanoseconds m = (end - release_ + period - 1) / period;
      next = release_ + m * period;
      bump(skipped_, static_cast<std::uint64_t>(m - 1));
    }
  }
  release_ = next;
  return next;
}

CycleCounters DeadlineAccounting::counters() const noexcept {
  CycleCounters c;
  c.cycles = cycles_.load(std::memory_order_relaxed);
  c.overruns = overruns_.load(std::memory_order_relaxed);
  c.skipped_releases = skipped_.load(std::memory_order_relaxed);
  c.late_wakeups = late_wakeups_.load(std::memory_order_relaxed);
  c.worst_overrun = worst_overrun_.load(std::memory_order_relaxed);
  return c;
}

ExecutorStats DeadlineAccounting::stats() const noexcept {
  return ExecutorStats{counters(), wake_latency_.summary(), compute_.summary()};
}

// ---------------------------------------------------------------------------------------------------
LockstepRunner::LockstepRunner(Task& task, vf2::hal::ManualClock& clock, const ScheduleConfig& config)
    : task_(task),
      clock_(clock),
      accounting_(config, clock.now()),
      host_compute_(config.histogram_bucket, config.histogram_buckets) {}

void LockstepRunner::step() {
  const Nanoseconds release = accounting_.release();
  if (clock_.now() < release) clock_.set(release);  // the lockstep "sleep"
  const Nanoseconds wake = clock_.now();
  const Nanoseconds host_start = monotonic_now();
  task_.begin_cycle(accounting_.counters());
  task_.tick(wake);
  host_compute_.record(monotonic_now() - host_start);
  accounting_.complete_cycle(wake, clock_.now());
}

void LockstepRunner::run(std::uint64_t cycles) {
  for (std::uint64_t i = 0; i < cycles; ++i) step();
}

// ---------------------------------------------------------------------------------------------------
RealtimeRunner::RealtimeRunner(Task& task, const RealtimeRunnerConfig& config) : task_(task), config_(config) {
  (void)checked(config.schedule);
}

RealtimeRunner::~RealtimeRunner() { stop(); }

RtReport RealtimeRunner::start() {
  if (thread_) throw std::logic_error("vf2::rtos::RealtimeRunner::start: already running");
  stop_requested_.store(false, std::memory_order_relaxed);
  accounting_ = std::make_unique<DeadlineAccounting>(config_.schedule, 0);
  thread_ = std::make_unique<RtThread>(config_.thread, [this] { loop(); });
  report_ = thread_->report();
  if (config_.warn_if_degraded) warn_once_if_degraded(report_);
  return report_;
}

void RealtimeRunner::loop() {
  const Nanoseconds period = config_.schedule.period;
  const Nanoseconds start = monotonic_now();
  Nanoseconds release = start + period;
  if (config_.release_phase >= 0) {
    // The next grid point (whole periods + phase) at least one period away.
    const Nanoseconds phase = config_.release_phase % period;
    release = ((start - phase) / period + 2) * period + phase;
  }
  accounting_->set_first_release(release);
  while (!stop_requested_.load(std::memory_order_acquire)) {
    sleep_until(release);
    const Nanoseconds wake = monotonic_now();
    task_.begin_cycle(accounting_->counters());
    task_.tick(wake);
    const Nanoseconds end = monotonic_now();
    release = accounting_->complete_cycle(wake, end);
  }
}

void RealtimeRunner::stop() {
  if (!thread_) return;
  stop_requested_.store(true, std::memory_order_release);
  thread_->join();
  thread_.reset();
}

ExecutorStats RealtimeRunner::run_for(Nanoseconds duration) {
  start();
  sleep_until(monotonic_now() + duration);
  stop();
  return stats();
}

ExecutorStats RealtimeRunner::stats() const noexcept {
  return accounting_ ? accounting_->stats() : ExecutorStats{};
}

}  // namespace vf2::rtos
