// TripleBuffer and Seqlock: latest-value semantics single-threaded, and no torn or backwards reads
// with a writer and a reader thread.
#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "vf2/rtos/seqlock.hpp"
#include "vf2/rtos/triple_buffer.hpp"

using vf2::rtos::Seqlock;
using vf2::rtos::TripleBuffer;

namespace {
// 8 words that are all functions of one sequence number: any mix of two writes is detected.
struct Sample {
  std::array<std::uint64_t, 8> words{};
};
Sample make_sample(std::uint64_t seq) {
  Sample s;
  for (std::size_t i = 0; i < s.words.size(); ++i) s.words[i] = seq * (2 * i + 1) + i;
  return s;
}
bool consistent(const Sample& s) { return make_sample(s.words[0]).words == s.words; }
}  // namespace

TEST_CASE("TripleBuffer returns the initial value, then always the newest write", "[rtos][triple]") {
  TripleBuffer<int> buffer(-1);
  int out = 0;
  CHECK_FALSE(buffer.read(out));
  CHECK(out == -1);
  buffer.write(1);
  CHECK(buffer.read(out));
  CHECK(out == 1);
  CHECK_FALSE(buffer.read(out));  // no new write: same value, not fresh
  CHECK(out == 1);
  buffer.write(2);
  buffer.write(3);
  buffer.write(4);  // the reader missed 2 and 3: only the newest counts
  CHECK(buffer.read(out));
  CHECK(out == 4);
  for (int i = 5; i < 100; ++i) {
    buffer.write(i);
    REQUIRE(buffer.read(out));
    REQUIRE(out == i);
  }
}

TEST_CASE("TripleBuffer under a writer and a reader thread: whole values, never older than seen",
          "[rtos][triple][threads]") {
  constexpr std::uint64_t kWrites = 1'000'000;
  TripleBuffer<Sample> buffer(make_sample(0));
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) buffer.write(make_sample(i));
  });
  std::uint64_t last = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t fresh_reads = 0;
  Sample s;
  while (last < kWrites) {
    if (buffer.read(s)) ++fresh_reads;
    if (!consistent(s)) ++torn;
    if (s.words[0] < last) ++backwards;
    last = s.words[0];
  }
  writer.join();
  CHECK(torn == 0);
  CHECK(backwards == 0);
  CHECK(last == kWrites);
  CHECK(fresh_reads >= 1);
}

TEST_CASE("Seqlock stores and reads whole values and counts versions", "[rtos][seqlock]") {
  Seqlock<Sample> lock(make_sample(7));
  Sample s;
  REQUIRE(lock.try_read(s));
  CHECK(s.words == make_sample(7).words);
  CHECK(lock.version() == 1);
  lock.store(make_sample(8));
  lock.store(make_sample(9));
  CHECK(lock.version() == 3);
  REQUIRE(lock.read(s));
  CHECK(s.words == make_sample(9).words);

  struct Odd {  // a size that is not a multiple of 8 bytes
    std::uint8_t a;
    std::uint16_t b;
    std::uint8_t c;
  };
  Seqlock<Odd> odd(Odd{1, 2, 3});
  Odd o{};
  REQUIRE(odd.read(o));
  CHECK(o.a == 1);
  CHECK(o.b == 2);
  CHECK(o.c == 3);
}

TEST_CASE("Seqlock under a writer and two reader threads: no torn or backwards reads", "[rtos][seqlock][threads]") {
  constexpr std::uint64_t kWrites = 500'000;
  Seqlock<Sample> lock(make_sample(0));
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) lock.store(make_sample(i));
    done.store(true, std::memory_order_release);
  });
  auto reader = [&](std::uint64_t& torn, std::uint64_t& backwards, std::uint64_t& reads) {
    std::uint64_t last = 0;
    Sample s;
    while (!done.load(std::memory_order_acquire) || last < kWrites) {
      if (!lock.try_read(s)) continue;
      ++reads;
      if (!consistent(s)) ++torn;
      if (s.words[0] < last) ++backwards;
      last = s.words[0];
    }
  };
  std::uint64_t torn1 = 0, back1 = 0, reads1 = 0, torn2 = 0, back2 = 0, reads2 = 0;
  std::thread reader2([&] { reader(torn2, back2, reads2); });
  reader(torn1, back1, reads1);
  reader2.join();
  writer.join();
  CHECK(torn1 + torn2 == 0);
  CHECK(back1 + back2 == 0);
  CHECK(reads1 > 0);
  CHECK(reads2 > 0);
  CHECK(lock.version() == kWrites + 1);
}
