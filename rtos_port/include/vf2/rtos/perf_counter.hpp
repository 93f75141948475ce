#pragma once
// Named elapsed-time counters for sections of a tick (haptic read, VF², FC, write …), in the spirit of
// PX4's perf counters: count, min, max, mean, p50/p99/p99.9 from a fixed-bucket histogram. add() and
// ScopedPerf are real-time safe (no allocation, O(1)); report()/format() are for the status thread.
#include <string>

#include "vf2/rtos/histogram.hpp"
#include "vf2/rtos/monotonic_clock.hpp"

namespace vf2::rtos {

class PerfCounter {
 public:
  explicit PerfCounter(std::string name, Nanoseconds bucket_width = 1000, std::size_t bucket_count = 10'000)
      : name_(std::move(name)), histogram_(bucket_width, bucket_count) {}

  void add(Nanoseconds elapsed) noexcept { histogram_.record(elapsed); }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] HistogramSummary summary() const noexcept { return histogram_.summary(); }
  [[nodiscard]] const Histogram& histogram() const noexcept { return histogram_; }
  // "fc_step: 1000 events, mean 12.3 us, min 10.0 us, max 48.1 us, p50 12.0 us, p99 30.0 us, p99.9 48.0 us"
  [[nodiscard]] std::string format() const;

 private:
  std::string name_;
  Histogram histogram_;
};

// Measures the enclosing scope on CLOCK_MONOTONIC into a PerfCounter.
class ScopedPerf {
 public:
  explicit ScopedPerf(PerfCounter& counter) noexcept : counter_(counter), start_(monotonic_now()) {}
  ~ScopedPerf() { counter_.add(monotonic_now() - start_); }
  ScopedPerf(const ScopedPerf&) = delete;
  ScopedPerf& operator=(const ScopedPerf&) = delete;

 private:
  PerfCounter& counter_;
  Nanoseconds start_;
};

}  // namespace vf2::rtos
