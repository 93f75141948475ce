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
