#include "vf2/rtos/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vf2::rtos {

Histogram::Histogram(Nanoseconds bucket_width, std::size_t bucket_count)
    : width_(bucket_width), buckets_count_(bucket_count) {
  if (bucket_width <= 0 || bucket_count == 0)
    throw std::invalid_argument("vf2::rtos::Histogram: bucket width (" + std::to_string(bucket_width) +
                                " ns) and bucket count (" + std::to_string(bucket_count) + ") must be positive");
  buckets_ = std::make_unique<std::atomic<std::uint64_t>[]>(bucket_count);
  reset();
}

void Histogram::reset() noexcept {
  for (std::size_t i = 0; i < buckets_count_; ++i) buckets_[i].store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  overflow_.store(0, std::memory_order_relaxed);
  min_.store(std::numeric_limits<Nanoseconds>::max(), std::memory_order_relaxed);
  max_.store(std::numeric_limits<Nanoseconds>::min(), std::memory_order_relaxed);
  sum_.store(0, std::memory_order_relaxed);
}

void Histogram::record(Nanoseconds value) noexcept {
  const Nanoseconds clamped = value < 0 ? 0 : value;
  const auto index = static_cast<std::uint64_t>(clamped / width_);
  if (index < buckets_count_)
    bump(buckets_[index], 1);
  else
    bump(overflow_, 1);
  bump(count_, 1);
  if (value < min_.load(std::memory_order_relaxed)) min_.store(value, std::memory_order_relaxed);
  if (value > max_.load(std::memory_order_relaxed)) max_.store(value, std::memory_order_relaxed);
  sum_.store(sum_.load(std::memory_order_relaxed) + value, std::memory_order_relaxed);
}

void Histogram::add_to_bucket(std::size_t index, std::uint64_t n) noexcept {
  if (n == 0) return;
  const Nanoseconds low = static_cast<Nanoseconds>(std::min(index, buckets_count_)) * width_;
  if (index < buckets_count_) {
    bump(buckets_[index], n);
    // The mean of imported samples uses the bucket centre.
    sum_.store(sum_.load(std::memory_order_relaxed) + static_cast<Nanoseconds>(n) * (low + width_ / 2),
               std::memory_order_relaxed);
  } else {
    bump(overflow_, n);
    sum_.store(sum_.load(std::memory_order_relaxed) + static_cast<Nanoseconds>(n) * low, std::memory_order_relaxed);
  }
  bump(count_, n);
  if (low < min_.load(std::memory_order_relaxed)) min_.store(low, std::memory_order_relaxed);
  const Nanoseconds high = index < buckets_count_ ? low + width_ - 1 : low;
  if (high > max_.load(std::memory_order_relaxed)) max_.store(high, std::memory_order_relaxed);
}

void Histogram::set_extremes(Nanoseconds min, Nanoseconds max) noexcept {
  min_.store(min, std::memory_order_relaxed);
  max_.store(max, std::memory_order_relaxed);
}

void Histogram::merge(const Histogram& other) {
  if (other.width_ != width_ || other.buckets_count_ != buckets_count_)
    throw std::invalid_argument("vf2::rtos::Histogram::merge: shapes differ (" + std::to_string(width_) + " ns x " +
                                std::to_string(buckets_count_) + " vs " + std::to_string(other.width_) + " ns x " +
                                std::to_string(other.buckets_count_) + ")");
  if (other.count() == 0) return;
  for (std::size_t i = 0; i < buckets_count_; ++i) bump(buckets_[i], other.bucket(i));
  bump(overflow_, other.overflow());
  bump(count_, other.count());
  sum_.store(sum_.load(std::memory_order_relaxed) + other.sum_.load(std::memory_order_relaxed),
             std::memory_order_relaxed);
  const Nanoseconds omin = other.min_.load(std::memory_order_relaxed);
  const Nanoseconds omax = other.max_.load(std::memory_order_relaxed);
  if (omin < min_.load(std::memory_order_relaxed)) min_.store(omin, std::memory_order_relaxed);
  if (omax > max_.load(std::memory_order_relaxed)) max_.store(omax, std::memory_order_relaxed);
}

std::uint64_t Histogram::bucket(std::size_t index) const noexcept {
  return index < buckets_count_ ? buckets_[index].load(std::memory_order_relaxed) : overflow();
}

Nanoseconds Histogram::percentile(double p) const noexcept {
  // Sum the buckets instead of trusting count_: under a live writer the two may differ by a few.
  std::uint64_t total = overflow();
  for (std::size_t i = 0; i < buckets_count_; ++i) total += buckets_[i].load(std::memory_order_relaxed);
  if (total == 0) return 0;
  const double clamped_p = std::clamp(p, 0.0, 1.0);
  auto rank = static_cast<std::uint64_t>(std::ceil(clamped_p * static_cast<double>(total)));
  rank = std::clamp<std::uint64_t>(rank, 1, total);
  const Nanoseconds lo = min_.load(std::memory_order_relaxed);
  const Nanoseconds hi = max_.load(std::memory_order_relaxed);
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < buckets_count_; ++i) {
    cumulative += buckets_[i].load(std::memory_order_relaxed);
    if (cumulative >= rank) return std::clamp(static_cast<Nanoseconds>(i) * width_, lo, std::max(lo, hi));
  }
  return hi;  // the rank lies in the overflow
}

HistogramSummary Histogram::summary() const noexcept {
  HistogramSummary s;
  s.count = count();
  s.overflow = overflow();
  if (s.count == 0) return s;
  s.min = min_.load(std::memory_order_relaxed);
  s.max = max_.load(std::memory_order_relaxed);
  s.mean = static_cast<double>(sum_.load(std::memory_order_relaxed)) / static_cast<double>(s.count);
  s.p50 = percentile(0.50);
  s.p99 = percentile(0.99);
  s.p999 = percentile(0.999);
  return s;
}

}  // namespace vf2::rtos
