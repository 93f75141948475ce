#pragma once
// Time as the runtime sees it: monotonic nanoseconds. The sim board's lockstep clock is a
// ManualClock advanced by the executor; the real clock (CLOCK_MONOTONIC) lives in rtos_port.
// Drivers and mocks take `now` as an argument of their non-blocking poll/read/write calls, so the
// same code runs in lockstep (deterministic, faster than real time) and in real time.
#include <cstdint>

namespace vf2::hal {

using Nanoseconds = std::int64_t;
inline constexpr Nanoseconds kNsPerMs = 1'000'000;
inline constexpr Nanoseconds kNsPerSec = 1'000'000'000;

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual Nanoseconds now() const = 0;
};

// Lockstep simulated time: moves only when told to.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Nanoseconds start = 0) : now_(start) {}
  [[nodiscard]] Nanoseconds now() const override { return now_; }
  void advance(Nanoseconds dt) { now_ += dt; }
  void set(Nanoseconds t) { now_ = t; }

 private:
  Nanoseconds now_;
};

}  // namespace vf2::hal
