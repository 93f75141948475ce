#pragma once
// Seqlock for a small trivially-copyable value with one writer and any number of readers: the writer
// never waits; a reader retries while a write is in progress (readers cannot starve a 1 kHz writer in
// practice, and try_read() bounds the attempts for a real-time reader).
//
// Memory model: the payload is stored as 64-bit words in std::atomic cells (relaxed stores bracketed
// by release, acquire loads), not memcpy'd into plain memory — a plain-memory seqlock is a data race
// by the C++ standard and ThreadSanitizer rightly reports it. With release stores of the words after
// the odd sequence number, a reader that sees any word of write k also sees seq ≥ 2k+1, so the
// seq re-check catches every torn read. No standalone fences (TSan cannot model them).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace vf2::rtos {

template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "Seqlock<T>: T must be trivially copyable");
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  Seqlock() { store(T{}); }
  explicit Seqlock(const T& initial) { store(initial); }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  // Writer only.
  void store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: write in progress
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);  // even: stable
  }

  // One attempt: true and `out` filled when no write overlapped the read.
  bool try_read(T& out) const noexcept {
    const std::uint64_t before = seq_.load(std::memory_order_acquire);
    if ((before & 1U) != 0) return false;
    std::array<std::uint64_t, kWords> words{};
    for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) != before) return false;
    std::memcpy(static_cast<void*>(&out), words.data(), sizeof(T));  // T is trivially copyable
    return true;
  }

  // Retries until a consistent copy (at most max_attempts; returns false if never consistent).
  bool read(T& out, std::uint32_t max_attempts = 1'000'000) const noexcept {
    for (std::uint32_t i = 0; i < max_attempts; ++i)
      if (try_read(out)) return true;
    return false;
  }

  // Number of completed stores (the initial value counts as the first).
  [[nodiscard]] std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace vf2::rtos
