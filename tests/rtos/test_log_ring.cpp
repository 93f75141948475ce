// The real-time-safe log ring: formatting happens on the drain side, drops are counted and reported.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "vf2/rtos/log_ring.hpp"

using namespace vf2::rtos;

TEST_CASE("Log messages are formatted on the drain side from the static format and numeric args",
          "[rtos][log]") {
  LogRing ring(8, "control");
  REQUIRE(ring.log(1'500'000'000, LogLevel::kWarn, "q{} = {} rad, n = {}", 3, -0.25, 7u));
  REQUIRE(ring.log(2'000'000'001, LogLevel::kError, "no placeholders", 1, 2.5));
  REQUIRE(ring.log(0, LogLevel::kInfo, "missing {} and {}", 42));
  LogRecord r;
  REQUIRE(ring.try_pop(r));
  CHECK(format_log_message(r) == "q3 = -0.25 rad, n = 7");
  CHECK(format_log_record(r, "control") == "[     1.500000000] WARN  control: q3 = -0.25 rad, n = 7");
  REQUIRE(ring.try_pop(r));
  CHECK(format_log_message(r) == "no placeholders 1 2.5");  // arguments are never hidden
  CHECK(format_log_record(r, "x").rfind("[     2.000000001] ERROR x: ", 0) == 0);
  REQUIRE(ring.try_pop(r));
  CHECK(format_log_message(r) == "missing 42 and {?}");
  std::int64_t big = -9'000'000'000'000'000'000;
  std::uint64_t huge = 18'000'000'000'000'000'000u;
  REQUIRE(ring.log(0, LogLevel::kDebug, "{} {}", big, huge));
  REQUIRE(ring.try_pop(r));
  CHECK(format_log_message(r) == "-9000000000000000000 18000000000000000000");
}

TEST_CASE("A full log ring drops and counts, the drainer reports the loss after the kept lines",
          "[rtos][log]") {
  LogRing ring(8, "control");
  int accepted = 0;
  for (int i = 0; i < 20; ++i) accepted += ring.log(i, LogLevel::kInfo, "tick {}", i) ? 1 : 0;
  CHECK(accepted == 8);
  CHECK(ring.dropped() == 12);
  CHECK(ring.pushed() == 8);
  std::vector<std::string> lines;
  LogDrainer drainer([&lines](const std::string& line) { lines.push_back(line); });
  drainer.add(ring);
  CHECK(drainer.drain_once() == 9);
  REQUIRE(lines.size() == 9);
  CHECK_THAT(lines[0], Catch::EndsWith("control: tick 0"));
  CHECK_THAT(lines[7], Catch::EndsWith("control: tick 7"));
  CHECK(lines[8] == "[log] control: 12 records dropped (ring of 8 records was full); 12 dropped in total");
  CHECK(drainer.dropped_reported() == 12);
  // Only new losses are reported again.
  CHECK(drainer.drain_once() == 0);
  ring.log(0, LogLevel::kInfo, "after");
  CHECK(drainer.drain_once() == 1);
}

TEST_CASE("Log ring with an RT producer thread and the drainer thread: written + dropped = logged",
          "[rtos][log][threads]") {
  constexpr int kRecords = 200'000;
  LogRing ring(256, "rt");
  std::atomic<std::uint64_t> record_lines{0};
  std::atomic<std::uint64_t> drop_lines{0};
  std::int64_t last_seen = -1;
  bool in_order = true;
  LogDrainer drainer(
      [&](const std::string& line) {
        if (line.rfind("[log]", 0) == 0) {
          drop_lines.fetch_add(1);
          return;
        }
        const auto pos = line.rfind(' ');
        const std::int64_t value = std::stoll(line.substr(pos + 1));
        if (value <= last_seen) in_order = false;
        last_seen = value;
        record_lines.fetch_add(1);
      },
      1'000'000);
  drainer.add(ring);
  drainer.start();
  std::thread producer([&] {
    for (int i = 0; i < kRecords; ++i) ring.log(i, LogLevel::kInfo, "value {}", i);
  });
  producer.join();
  drainer.stop();
  CHECK(in_order);
  CHECK(record_lines.load() + ring.dropped() == kRecords);
  CHECK(drainer.written() == record_lines.load());
  CHECK(drainer.dropped_reported() == ring.dropped());
  CHECK((ring.dropped() == 0) == (drop_lines.load() == 0));
}
