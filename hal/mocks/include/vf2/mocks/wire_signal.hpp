#pragma once
// WireSignal: one boolean carried by what crosses a mock's wire (the blast-valve bit of an RPDO the
// node received, a non-zero force in a packet the Falcon received, ...), with the mock's own
// timestamps of its edges. It is how the safety figures are measured where the user stands — on the
// wires, in the devices' clock — instead of inside the controller that is being judged.
//
// observe() is called for every frame / packet that carries the signal; only edges are stored (a
// fixed ring, no allocation), each with the last time the previous level was seen before it (for the
// DENSO's "motion" signal the off edge is a `$H` and that time is the last `$J`).
#include <array>
#include <cstddef>
#include <cstdint>

#include "vf2/hal/clock.hpp"

namespace vf2::mocks {

class WireSignal {
 public:
  static constexpr std::size_t kCapacity = 1024;  // edges kept; older ones are forgotten (counted)
  static constexpr hal::Nanoseconds kNever = -1;

  struct Edge {
    hal::Nanoseconds at = kNever;          // the first frame carrying the new level
    hal::Nanoseconds previous_last = kNever;  // the last frame carrying the old level before it
    bool level = false;
  };

  void observe(bool level, hal::Nanoseconds at) {
    if (!seen_ || level != level_) {
      Edge& e = ring_[(head_ + count_) % kCapacity];
      if (count_ == kCapacity) {
        head_ = (head_ + 1) % kCapacity;  // overwrite the oldest
        ++forgotten_;
      } else {
        ++count_;
      }
      e = Edge{at, seen_ ? last_seen_ : kNever, level};
      level_ = level;
      seen_ = true;
    }
    last_seen_ = at;
  }

  [[nodiscard]] bool seen() const { return seen_; }
  [[nodiscard]] bool level() const { return level_; }              // as last seen on the wire
  [[nodiscard]] hal::Nanoseconds last_seen() const { return seen_ ? last_seen_ : kNever; }
  [[nodiscard]] std::size_t edges() const { return count_; }
  [[nodiscard]] std::uint64_t forgotten() const { return forgotten_; }

  // The level last seen at or before `t`; false in `known` when nothing was seen by then (or those
  // edges were forgotten).
  [[nodiscard]] bool level_at(hal::Nanoseconds t, bool& known) const {
    known = false;
    bool lvl = false;
    for (std::size_t i = 0; i < count_; ++i) {
      const Edge& e = ring_[(head_ + i) % kCapacity];
      if (e.at > t) break;
      lvl = e.level;
      known = true;
    }
    return lvl;
  }

  // The first edge to `level` at or after `t`; Edge::at == kNever when there is none (yet).
  [[nodiscard]] Edge first_edge_to(bool level, hal::Nanoseconds t) const {
    for (std::size_t i = 0; i < count_; ++i) {
      const Edge& e = ring_[(head_ + i) % kCapacity];
      if (e.at >= t && e.level == level) return e;
    }
    return Edge{};
  }

 private:
  std::array<Edge, kCapacity> ring_{};
  std::size_t head_ = 0, count_ = 0;
  std::uint64_t forgotten_ = 0;
  bool seen_ = false, level_ = false;
  hal::Nanoseconds last_seen_ = kNever;
};

}  // namespace vf2::mocks
