#pragma once
// The monotonic clock in nanoseconds, for the tools' own timing (commissioning commands, the mocks they
// run against). Not for the real-time path: the boards have their clocks in rtos_port.
#include <chrono>
#include <cstdint>

namespace vf2::tools {

[[nodiscard]] inline std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace vf2::tools
