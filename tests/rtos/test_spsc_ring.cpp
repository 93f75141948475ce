// SpscRing: capacity rules, FIFO order, wrap-around, and two threads passing millions of items
// (lossless when the producer waits for space, counted loss when it does not).
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "vf2/rtos/spsc_ring.hpp"

using vf2::rtos::SpscRing;

namespace {
// A payload whose halves must agree: a torn or stale slot read shows up as a mismatch.
struct Item {
  std::uint64_t seq = 0;
  std::uint64_t check = 0;
};
constexpr std::uint64_t kMix = 0x9E3779B97F4A7C15ULL;
Item make_item(std::uint64_t seq) { return Item{seq, seq * kMix}; }
}  // namespace

TEST_CASE("SpscRing rejects capacities that are not powers of two >= 2", "[rtos][spsc]") {
  CHECK_THROWS_AS(SpscRing<int>(0), std::invalid_argument);
  CHECK_THROWS_AS(SpscRing<int>(1), std::invalid_argument);
  CHECK_THROWS_AS(SpscRing<int>(6), std::invalid_argument);
  CHECK_THROWS_WITH(SpscRing<int>(1000), Catch::Contains("power of two") && Catch::Contains("1000"));
  CHECK(SpscRing<int>(2).capacity() == 2);
  CHECK(SpscRing<int>(1024).capacity() == 1024);
}

TEST_CASE("SpscRing holds exactly its capacity, in FIFO order, across wrap-around", "[rtos][spsc]") {
  SpscRing<int> ring(8);
  int out = -1;
  CHECK_FALSE(ring.try_pop(out));
  for (int i = 0; i < 8; ++i) REQUIRE(ring.try_push(i));
  CHECK(ring.size_approx() == 8);
  CHECK_FALSE(ring.try_push(99));  // full: refused, nothing overwritten
  for (int i = 0; i < 8; ++i) {
    REQUIRE(ring.try_pop(out));
    CHECK(out == i);
  }
  CHECK_FALSE(ring.try_pop(out));
  // Many laps with the ring partly filled: indices wrap the slot array many times.
  int next_in = 100;
  int next_out = 100;
  for (int lap = 0; lap < 1000; ++lap) {
    for (int k = 0; k < 5; ++k) REQUIRE(ring.try_push(next_in++));
    for (int k = 0; k < 5; ++k) {
      REQUIRE(ring.try_pop(out));
      REQUIRE(out == next_out++);
    }
  }
  CHECK(ring.size_approx() == 0);
}

TEST_CASE("SpscRing passes 2 million items between threads without loss or reordering", "[rtos][spsc][threads]") {
  constexpr std::uint64_t kItems = 2'000'000;
  SpscRing<Item> ring(1024);
  std::uint64_t full_retries = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems; ++i) {
      while (!ring.try_push(make_item(i))) {
        ++full_retries;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t mismatches = 0;
  Item item;
  while (expected < kItems) {
    if (ring.try_pop(item)) {
      if (item.seq != expected || item.check != item.seq * kMix) ++mismatches;
      expected = item.seq + 1;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  CHECK(mismatches == 0);
  CHECK(expected == kItems);
  CHECK_FALSE(ring.try_pop(item));
}

TEST_CASE("SpscRing with a non-waiting producer: every item is either received in order or counted lost",
          "[rtos][spsc][threads]") {
  constexpr std::uint64_t kItems = 1'000'000;
  SpscRing<Item> ring(64);
  std::atomic<bool> done{false};
  std::uint64_t refused = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems; ++i)
      if (!ring.try_push(make_item(i))) ++refused;
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0;
  std::uint64_t last = 0;
  bool first = true;
  std::uint64_t order_errors = 0;
  Item item;
  for (;;) {
    if (ring.try_pop(item)) {
      if (item.check != item.seq * kMix || (!first && item.seq <= last)) ++order_errors;
      first = false;
      last = item.seq;
      ++received;
      if ((received & 0xFF) == 0) std::this_thread::yield();  // a slow consumer: make the ring fill
    } else if (done.load(std::memory_order_acquire)) {
      if (!ring.try_pop(item)) break;
      if (item.check != item.seq * kMix || (!first && item.seq <= last)) ++order_errors;
      first = false;
      last = item.seq;
      ++received;
    }
  }
  producer.join();
  CHECK(order_errors == 0);
  CHECK(received + refused == kItems);  // nothing vanished: kept or counted
  CHECK(received >= ring.capacity());
}
