#pragma once
// 64-bit FNV-1a (Fowler–Noll–Vo): offset basis 14695981039346656037, prime 1099511628211. A running
// hash of telemetry so two lockstep runs can be compared bit for bit with one number.
#include <cstddef>
#include <cstdint>

namespace vf2::rtos {

class Fnv1a64 {
 public:
  static constexpr std::uint64_t kOffsetBasis = 14695981039346656037ULL;
  static constexpr std::uint64_t kPrime = 1099511628211ULL;

  constexpr void update(const void* data, std::size_t size) noexcept {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= bytes[i];
      hash_ *= kPrime;
    }
  }
  [[nodiscard]] constexpr std::uint64_t value() const noexcept { return hash_; }

 private:
  std::uint64_t hash_ = kOffsetBasis;
};

}  // namespace vf2::rtos
