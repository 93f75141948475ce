#pragma once
// A fixed-bucket latency/duration histogram in the style of cyclictest's `-h`: bucket i counts values
// in [i·width, (i+1)·width), values beyond the last bucket go to an overflow count (their maximum is
// still tracked exactly). The buckets are allocated once at construction; record() never allocates,
// never locks and is O(1), so it runs inside the real-time loop.
//
// One writer, any number of readers: every cell is a std::atomic updated by the single writer with
// relaxed load+store (no lock prefix on x86), so a reader thread may take a summary() while the loop
// runs (a consistent-enough live view; exact once the writer has stopped) without a data race.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include "vf2/hal/clock.hpp"

namespace vf2::rtos {

using vf2::hal::Nanoseconds;

// Statistics of one histogram, in nanoseconds. Percentiles are nearest-rank over the buckets: the
// lower edge of the bucket holding the ⌈p·count⌉-th smallest value (the convention of cyclictest's
// integer-microsecond histogram), clamped to [min, max]; a rank that falls into the overflow is
// reported as max (the true value lies between the histogram range and max).
struct HistogramSummary {
  std::uint64_t count = 0;
  std::uint64_t overflow = 0;  // values ≥ range()
  Nanoseconds min = 0;
  Nanoseconds max = 0;
  double mean = 0.0;
  Nanoseconds p50 = 0;
  Nanoseconds p99 = 0;
  Nanoseconds p999 = 0;
};

class Histogram {
 public:
  // bucket_width > 0 and bucket_count > 0, else std::invalid_argument (init time only).
  explicit Histogram(Nanoseconds bucket_width = 1000, std::size_t bucket_count = 10'000);

  Histogram(const Histogram&) = delete;
  Histogram& operator=(const Histogram&) = delete;

  // Single writer. Negative values (cannot happen on a monotonic clock) count in bucket 0.
  void record(Nanoseconds value) noexcept;
  // Adds `n` samples to bucket `index` (or to the overflow when index ≥ bucket_count) — for importing
  // another tool's histogram (cyclictest). min/max are widened to the bucket's edges unless given by
  // set_extremes(). Single writer.
  void add_to_bucket(std::size_t index, std::uint64_t n) noexcept;
  void set_extremes(Nanoseconds min, Nanoseconds max) noexcept;
  // Adds another histogram of the same shape (bucket width and count) to this one, e.g. the rounds
  // of a benchmark. std::invalid_argument on a shape mismatch. Not while either is being written.
  void merge(const Histogram& other);
  // Writer-side reset (not while another thread writes).
  void reset() noexcept;

  [[nodiscard]] Nanoseconds bucket_width() const noexcept { return width_; }
  [[nodiscard]] std::size_t bucket_count() const noexcept { return buckets_count_; }
  [[nodiscard]] Nanoseconds range() const noexcept {
    return width_ * static_cast<Nanoseconds>(buckets_count_);
  }
  [[nodiscard]] std::uint64_t bucket(std::size_t index) const noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t overflow() const noexcept { return overflow_.load(std::memory_order_relaxed); }
  // p in (0, 1]; see HistogramSummary for the definition. 0 when empty.
  [[nodiscard]] Nanoseconds percentile(double p) const noexcept;
  [[nodiscard]] HistogramSummary summary() const noexcept;

 private:
  static void bump(std::atomic<std::uint64_t>& cell, std::uint64_t n) noexcept {
    cell.store(cell.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }

  Nanoseconds width_;
  std::size_t buckets_count_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> buckets_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<Nanoseconds> min_{std::numeric_limits<Nanoseconds>::max()};
  std::atomic<Nanoseconds> max_{std::numeric_limits<Nanoseconds>::min()};
  std::atomic<Nanoseconds> sum_{0};
};

}  // namespace vf2::rtos
