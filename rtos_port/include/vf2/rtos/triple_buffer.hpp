#pragma once
// Latest-value triple buffer: one writer publishes whole values, one reader always gets the newest
// complete one; neither ever waits for the other (wait-free, no allocation, no torn reads). Older
// values the reader never saw are overwritten — this is the "newest joint command" channel between
// the control loop and the robot-link thread, not a queue.
//
// Three slots: the writer owns `back_`, the reader owns `front_`, the third sits in `middle_`
// together with a FRESH bit. write() fills back_ and swaps it into the middle (marking it fresh);
// read() swaps the middle with front_ when it is fresh. The acq_rel exchange is the only
// synchronisation and orders the slot contents.
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "vf2/rtos/spsc_ring.hpp"

namespace vf2::rtos {

template <typename T>
class TripleBuffer {
  static_assert(std::is_nothrow_copy_assignable_v<T> && std::is_default_constructible_v<T>,
                "TripleBuffer<T>: T must be default-constructible and nothrow copy-assignable");

 public:
  TripleBuffer() = default;
  explicit TripleBuffer(const T& initial) { slots_.fill(initial); }
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // Writer only.
  void write(const T& value) noexcept {
    slots_[back_] = value;
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndexMask;
  }

  // Reader only: copies the newest value into `out` (the initial value before any write). Returns
  // true if it is a value not returned by a previous read().
  bool read(T& out) noexcept {
    const bool fresh = (middle_.load(std::memory_order_relaxed) & kFresh) != 0;
    if (fresh) front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask;
    out = slots_[front_];
    return fresh;
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  alignas(kCacheLine) std::uint8_t back_ = 0;            // writer
  alignas(kCacheLine) std::atomic<std::uint8_t> middle_{1};
  alignas(kCacheLine) std::uint8_t front_ = 2;           // reader
};

}  // namespace vf2::rtos
