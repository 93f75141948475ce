#pragma once
// The real clock of the runtime: CLOCK_MONOTONIC (never steps with NTP/date changes, the same clock
// clock_nanosleep(TIMER_ABSTIME) sleeps on, so deadlines and timestamps share one time base).
#include <ctime>
#include <string>

#include "vf2/hal/clock.hpp"

namespace vf2::rtos {

using vf2::hal::Nanoseconds;

[[nodiscard]] inline Nanoseconds monotonic_now() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Nanoseconds>(ts.tv_sec) * vf2::hal::kNsPerSec + static_cast<Nanoseconds>(ts.tv_nsec);
}

[[nodiscard]] inline timespec to_timespec(Nanoseconds t) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / vf2::hal::kNsPerSec);
  ts.tv_nsec = static_cast<long>(t % vf2::hal::kNsPerSec);
  return ts;
}

// vf2::hal::Clock on CLOCK_MONOTONIC.
class MonotonicClock final : public vf2::hal::Clock {
 public:
  [[nodiscard]] Nanoseconds now() const override { return monotonic_now(); }
};

// Sleeps until the absolute CLOCK_MONOTONIC time `t` (clock_nanosleep TIMER_ABSTIME). Restarts after
// signals (EINTR) without drift, because the target is absolute. Returns at once if `t` has passed.
void sleep_until(Nanoseconds t) noexcept;

// The wall-clock time (UTC) formatted by strftime: run-folder names, log lines and report stamps. Never in a
// real-time path (it allocates). kUtcCompact = "20261218T163000Z" (a file name), kUtcIso = "2026-12-18T16:30:00Z".
inline constexpr const char* kUtcCompact = "%Y%m%dT%H%M%SZ";
inline constexpr const char* kUtcIso = "%Y-%m-%dT%H:%M:%SZ";
[[nodiscard]] std::string utc_time_text(const char* strftime_format);

}  // namespace vf2::rtos
