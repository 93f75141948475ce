#pragma once
// Swapping the obstacle map while the controller runs (lock-free, the control thread never waits).
//
//  control thread, every tick:  const OccupancyMap* m = ex.begin_tick(); ... use m ...; ex.end_tick();
//  builder thread (not real time): build a new OccupancyMap, ex.publish(std::move(map)); then call
//                                  ex.try_reclaim() (e.g. in a sleep loop) until it returns true: the old
//                                  map is destroyed there, on the builder thread.
//
// Why it is safe: begin_tick marks `in_tick` and then reads `current`; publish exchanges `current` and
// then reads `in_tick` and the tick counter (all sequentially consistent). If it saw no tick in
// progress, every later tick reads the new map, so the old one is free at once; otherwise the old map is
// freed only after the tick counter has moved past the value read, i.e. after the tick that may hold it
// has ended. The control side does one store, one load, one fetch_add and one store: no loop, no wait.
#include <atomic>
#include <cstdint>
#include <memory>

#include "vf2/core/field/occupancy_map.hpp"

namespace vf2::field {

class MapExchange {
 public:
  MapExchange() = default;
  explicit MapExchange(std::unique_ptr<OccupancyMap> initial) : current_(initial.release()) {}
  MapExchange(const MapExchange&) = delete;
  MapExchange& operator=(const MapExchange&) = delete;
  ~MapExchange() {
    delete current_.load();
    delete retired_;
  }

  // Control thread.
  [[nodiscard]] const OccupancyMap* begin_tick() {
    in_tick_.store(true);
    return current_.load();
  }
  void end_tick() {
    ticks_.fetch_add(1);
    in_tick_.store(false);
  }

  // Builder thread (one publisher at a time). Returns false, and keeps `next`, while an earlier
  // retired map has not been reclaimed yet (call try_reclaim first).
  bool publish(std::unique_ptr<OccupancyMap>& next) {
    if (retired_ != nullptr && !try_reclaim()) return false;
    OccupancyMap* old = current_.exchange(next.release());
    const std::uint64_t ticks = ticks_.load();
    const bool busy = in_tick_.load();
    retired_ = old;
    retire_after_ = busy ? ticks : kFreeNow;
    try_reclaim();
    return true;
  }
  // Frees the retired map if no tick can still hold it; true when nothing is pending.
  bool try_reclaim() {
    if (retired_ == nullptr) return true;
    if (retire_after_ != kFreeNow && ticks_.load() <= retire_after_) return false;
    delete retired_;
    retired_ = nullptr;
    return true;
  }
  [[nodiscard]] bool reclaim_pending() const { return retired_ != nullptr; }
  [[nodiscard]] std::uint64_t ticks() const { return ticks_.load(); }

 private:
  static constexpr std::uint64_t kFreeNow = ~std::uint64_t{0};
  std::atomic<OccupancyMap*> current_{nullptr};
  std::atomic<bool> in_tick_{false};
  std::atomic<std::uint64_t> ticks_{0};
  // Builder-side only.
  OccupancyMap* retired_ = nullptr;
  std::uint64_t retire_after_ = kFreeNow;
};

}  // namespace vf2::field
