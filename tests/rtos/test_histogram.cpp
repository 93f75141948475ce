// Histogram: nearest-rank percentiles on 1 µs buckets, hand-worked.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "vf2/rtos/histogram.hpp"

using vf2::rtos::Histogram;

TEST_CASE("Histogram of 1..1000 us: min, max, mean and nearest-rank percentiles", "[rtos][histogram]") {
  Histogram h(1000, 10'000);  // 1 µs buckets up to 10 ms
  for (int us = 1; us <= 1000; ++us) h.record(us * 1000LL);
  const auto s = h.summary();
  CHECK(s.count == 1000);
  CHECK(s.overflow == 0);
  CHECK(s.min == 1000);
  CHECK(s.max == 1'000'000);
  CHECK(s.mean == Approx(500'500.0));  // (1 + 1000)/2 µs
  // rank ⌈0.5·1000⌉ = 500 → the 500th smallest value is 500 µs; ⌈0.99·1000⌉ = 990; ⌈0.999·1000⌉ = 999.
  CHECK(s.p50 == 500'000);
  CHECK(s.p99 == 990'000);
  CHECK(s.p999 == 999'000);
  CHECK(h.percentile(1.0) == 1'000'000);
}

TEST_CASE("Histogram percentiles report the bucket's lower edge, clamped to the observed range",
          "[rtos][histogram]") {
  Histogram h(1000, 100);
  // 10 samples at 12.3 µs, 12.9 µs …: all in bucket 12 → the lower edge 12 µs is below min 12.3 µs,
  // so the percentile is clamped up to min.
  for (int i = 0; i < 10; ++i) h.record(12'300 + 60 * i);
  CHECK(h.percentile(0.5) == 12'300);
  h.record(55'500);  // one in bucket 55
  CHECK(h.percentile(1.0) == 55'000);
  CHECK(h.summary().max == 55'500);
}

TEST_CASE("Histogram overflow: counted, and a percentile inside it reports the exact max", "[rtos][histogram]") {
  Histogram h(1000, 100);  // 100 µs range
  for (int i = 0; i < 998; ++i) h.record(10'000);
  h.record(250'000);
  h.record(400'000);
  const auto s = h.summary();
  CHECK(s.count == 1000);
  CHECK(s.overflow == 2);
  CHECK(s.p50 == 10'000);
  CHECK(s.p99 == 10'000);   // rank 990 ≤ 998
  CHECK(s.p999 == 400'000); // rank 999 falls into the overflow → max
  CHECK(s.max == 400'000);
}

TEST_CASE("Histogram imported bucket by bucket (cyclictest's format) gives the same percentiles",
          "[rtos][histogram]") {
  Histogram h(1000, 50);
  h.add_to_bucket(5, 10);   // ten samples of 5 µs
  h.add_to_bucket(7, 89);
  h.add_to_bucket(40, 1);
  h.add_to_bucket(80, 3);   // beyond the 50 µs range: overflow
  h.set_extremes(5000, 93'000);
  const auto s = h.summary();
  CHECK(s.count == 103);
  CHECK(s.overflow == 3);
  CHECK(s.p50 == 7000);      // rank 52
  CHECK(s.p99 == 93'000);    // rank ⌈101.97⌉ = 102 → overflow → max
  CHECK(h.percentile(100.0 / 103.0) == 40'000);  // rank 100
  CHECK(s.min == 5000);
}

TEST_CASE("Histogram: empty summary is zero, invalid shapes are refused", "[rtos][histogram]") {
  Histogram h;
  const auto s = h.summary();
  CHECK(s.count == 0);
  CHECK(s.p999 == 0);
  CHECK(h.percentile(0.5) == 0);
  CHECK_THROWS_AS(Histogram(0, 10), std::invalid_argument);
  CHECK_THROWS_AS(Histogram(1000, 0), std::invalid_argument);
  h.record(-5);  // impossible on a monotonic clock; counted in bucket 0, min keeps the truth
  CHECK(h.bucket(0) == 1);
  CHECK(h.summary().min == -5);
  h.reset();
  CHECK(h.count() == 0);
}

TEST_CASE("Histogram merge adds counts and widens the extremes, shapes must match", "[rtos][histogram]") {
  Histogram a(1000, 100);
  Histogram b(1000, 100);
  for (int i = 1; i <= 10; ++i) a.record(i * 1000);         // 1..10 µs
  for (int i = 11; i <= 20; ++i) b.record(i * 1000);        // 11..20 µs
  b.record(500'000);                                         // overflow
  a.merge(b);
  const auto s = a.summary();
  CHECK(s.count == 21);
  CHECK(s.overflow == 1);
  CHECK(s.min == 1000);
  CHECK(s.max == 500'000);
  CHECK(s.p50 == 11'000);  // rank 11
  CHECK(s.mean == Approx((210'000.0 + 500'000.0) / 21.0));
  Histogram other_shape(2000, 100);
  CHECK_THROWS_AS(a.merge(other_shape), std::invalid_argument);
}

#include <thread>

#include "vf2/rtos/perf_counter.hpp"

TEST_CASE("PerfCounter: PX4-style section statistics and their one-line format", "[rtos][perf]") {
  vf2::rtos::PerfCounter counter("fc_step");
  CHECK(counter.format() == "fc_step: 0 events");
  for (int i = 1; i <= 4; ++i) counter.add(i * 10'000);  // 10, 20, 30, 40 µs
  const auto s = counter.summary();
  CHECK(s.count == 4);
  CHECK(s.mean == Approx(25'000.0));
  CHECK(s.p50 == 20'000);  // rank 2
  CHECK(s.p99 == 40'000);  // rank 4
  CHECK(counter.format() ==
        "fc_step: 4 events, mean 25.0 us, min 10.0 us, max 40.0 us, p50 20.0 us, p99 40.0 us, p99.9 40.0 us");
  {
    const vf2::rtos::ScopedPerf scope(counter);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  CHECK(counter.summary().count == 5);
  CHECK(counter.summary().max >= 1'000'000);  // slept at least 1 ms
}
