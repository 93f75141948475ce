#pragma once
// The overrun budget as a sliding one-second window: "more than `budget` deadline overruns within any
// one second" stops the robot. A fixed window (reset every second) can absorb a burst that straddles,
// or lands exactly on, its rollover; a sliding window cannot. It keeps the times of the last budget + 1
// overruns in a fixed ring (budget ≤ kMaxBudget, the configuration's range), so the check is O(1) and
// nothing allocates.
#include <array>
#include <cstdint>

#include "vf2/hal/clock.hpp"

namespace vf2::runtime {

class OverrunWindow {
 public:
  static constexpr std::uint32_t kMaxBudget = 1000;  // [safety] overrun_budget_per_s is [0, 1000]
  static constexpr hal::Nanoseconds kWindow = hal::kNsPerSec;

  // A budget beyond kMaxBudget is clamped to it (the configuration reader refuses such values).
  explicit OverrunWindow(std::uint32_t budget) : budget_(budget < kMaxBudget ? budget : kMaxBudget) {}

  // The cumulative overrun count as seen at `now` (monotonic per source). New overruns are dated `now`.
  // A count lower than the last one (a restarted runner) starts counting again from it.
  void observe(hal::Nanoseconds now, std::uint64_t cumulative) {
    if (cumulative < last_) last_ = cumulative;
    std::uint64_t fresh = cumulative - last_;
    last_ = cumulative;
    const std::uint32_t cap = budget_ + 1u;
    if (fresh > cap) fresh = cap;  // only the newest budget + 1 matter
    for (std::uint64_t i = 0; i < fresh; ++i) {
      times_[head_] = now;
      head_ = (head_ + 1) % cap;
      if (stored_ < cap) ++stored_;
    }
  }

  // More than `budget` overruns dated within the last second (now − t < 1 s).
  [[nodiscard]] bool exceeded(hal::Nanoseconds now) const {
    const std::uint32_t cap = budget_ + 1u;
    if (stored_ < cap) return false;
    return now - times_[head_] < kWindow;  // head_ = the oldest of the last budget + 1
  }

  [[nodiscard]] std::uint32_t budget() const { return budget_; }
  [[nodiscard]] std::uint64_t total() const { return last_; }

 private:
  std::uint32_t budget_;
  std::uint64_t last_ = 0;
  std::uint32_t head_ = 0;
  std::uint32_t stored_ = 0;
  std::array<hal::Nanoseconds, kMaxBudget + 1> times_{};
};

}  // namespace vf2::runtime
