#pragma once
// Lock-free single-producer / single-consumer ring of fixed capacity (a power of two). Storage is
// allocated once in the constructor; try_push/try_pop never allocate, lock or block: wait-free, O(1).
//
// Indices are free-running 64-bit counters (they never wrap in practice: 2^64 pushes at 1 MHz is
// 584,000 years); slot = index & mask. Producer owns head_, consumer owns tail_; each caches the
// other's index so the common case touches only its own cache line. Release on publish / acquire on
// observe gives the happens-before edge that makes the slot contents visible.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace vf2::rtos {

inline constexpr std::size_t kCacheLine = 64;

template <typename T>
class SpscRing {
  static_assert(std::is_nothrow_copy_assignable_v<T> && std::is_default_constructible_v<T>,
                "SpscRing<T>: T must be default-constructible and nothrow copy-assignable");

 public:
  // capacity: a power of two ≥ 2, else std::invalid_argument (init time).
  explicit SpscRing(std::size_t capacity) : mask_(capacity - 1), slots_(nullptr) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0)
      throw std::invalid_argument("vf2::rtos::SpscRing: capacity must be a power of two >= 2, got " +
                                  std::to_string(capacity));
    slots_ = std::make_unique<T[]>(capacity);
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer only. False (and nothing stored) when full.
  bool try_push(const T& value) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ > mask_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ > mask_) return false;
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. False when empty.
  bool try_pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return mask_ + 1; }
  // Exact from either side when the other is idle; otherwise a snapshot.
  [[nodiscard]] std::size_t size_approx() const noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    return head >= tail ? static_cast<std::size_t>(head - tail) : 0;
  }
  [[nodiscard]] bool empty_approx() const noexcept { return size_approx() == 0; }

 private:
  const std::uint64_t mask_;
  std::unique_ptr<T[]> slots_;
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};  // next slot to write (producer)
  std::uint64_t cached_tail_ = 0;                            // producer's copy of tail_
  alignas(kCacheLine) std::atomic<std::uint64_t> tail_{0};  // next slot to read (consumer)
  std::uint64_t cached_head_ = 0;                            // consumer's copy of head_
};

}  // namespace vf2::rtos
