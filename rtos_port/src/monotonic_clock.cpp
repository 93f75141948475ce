#include "vf2/rtos/monotonic_clock.hpp"

#include <cerrno>

namespace vf2::rtos {

void sleep_until(Nanoseconds t) noexcept {
  const timespec target = to_timespec(t);
  // clock_nanosleep returns the error number (not -1/errno); EINTR: a signal arrived, sleep again to
  // the same absolute target (no drift accumulates, unlike a relative sleep).
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &target, nullptr) == EINTR) {
  }
}

}  // namespace vf2::rtos

std::string vf2::rtos::utc_time_text(const char* strftime_format) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  const std::size_t n = std::strftime(buf, sizeof buf, strftime_format, &tm);
  return std::string(buf, n);
}
