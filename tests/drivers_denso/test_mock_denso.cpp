// MockDenso on its own: driven with hand-written frames through the memory pipe, so what it does is
// checked without DensoLink in the loop.
#include <catch2/catch.hpp>

#include <string>

#include "rig.hpp"

using namespace denso_test;
namespace line = vf2::hal::line;
using vf2::mocks::MockDenso;

namespace {
struct Bench {
  explicit Bench(vf2::mocks::MockDensoConfig c) : mock(pipe.device(), c) {
    REQUIRE(pipe.host().open() == vf2::hal::StreamError::Ok);
    REQUIRE(pipe.device().open() == vf2::hal::StreamError::Ok);
  }
  void send(const std::string& s) {
    REQUIRE(pipe.host().write({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}, 0).bytes == s.size());
  }
  void send(std::size_t n, const line::FrameBuffer& b) { REQUIRE(pipe.host().write({b.data(), n}, 0).bytes == n); }
  std::string received() {
    std::string out;
    std::array<std::uint8_t, 256> buf{};
    for (;;) {
      const auto r = pipe.host().read(buf, 0);
      if (r.bytes == 0) break;
      out.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
    }
    return out;
  }
  void step_to(Nanoseconds until, Nanoseconds dt) {
    while (now < until) {
      now = std::min(now + dt, until);
      mock.step(now);
    }
  }
  vf2::hal::MemoryBytePipe pipe;
  MockDenso mock;
  Nanoseconds now = 0;
};
line::JointsMilliDeg j1(std::int32_t mdeg) { return {mdeg, 0, 0, 0, 0, 0}; }
}  // namespace

TEST_CASE("mock answers $Q with $S exactly wire time + response time + wire time later") {
  auto c = mock_config(38'400);
  Bench b(c);
  b.mock.step(0);
  b.send("$Q,00042*4B\r");  // checksum: XOR of "Q,00042" = 0x4B
  b.mock.step(0);
  // $Q on the wire 12 × 260.4 µs = 3.125 ms, +2.7 ms, then $S 71 bytes = 18.49 ms: 24.315 ms.
  b.step_to(24'314 * kUs, 1 * kUs);
  std::string s = b.received();
  CHECK(s.size() == 70);  // the CR is still on the wire
  b.step_to(24'316 * kUs, 1 * kUs);
  s += b.received();
  REQUIRE(s.size() == 71);
  const auto r = line::parse_frame(s);
  REQUIRE(r.ok());
  CHECK(r.frame.type == line::FrameType::State);
  CHECK(r.frame.seq == 42);
  CHECK(r.frame.flags == line::flag::kServoOn);
}

TEST_CASE("mock servo: max speed × override per joint, events at their own times whatever the step") {
  auto c = mock_config(115'200);
  c.max_speed = {1.0, 0.5, 1.0, 1.0, 1.0, 1.0};
  c.watchdog = 0;  // no host here to keep it fed
  auto run = [&](Nanoseconds dt) {
    Bench b(c);
    b.mock.step(0);
    line::FrameBuffer f{};
    b.send(line::format_speed(f, 1, 50), f);                      // override 50 %
    b.send(line::format_joint(f, 2, {20'000, 20'000, 0, 0, 0, 0}), f);  // J1, J2 to 20°
    b.mock.step(0);
    b.step_to(200 * kMs, dt);
    const double at_200ms = b.mock.q()[0];
    b.step_to(2 * vf2::hal::kNsPerSec, dt);
    return std::make_pair(at_200ms, b.mock.q());
  };
  const auto fine = run(10 * kUs);
  const auto coarse = run(50 * kMs);
  // J1: 0.5 rad/s from t0 = (16 + 66 bytes) × 86.8 µs + 2.7 ms = 9.818 ms after start.
  const double t0 = 82.0 * 10.0 / 115'200 + 0.0027;
  CHECK(fine.first == Approx(0.5 * (0.2 - t0)).margin(1e-6));
  CHECK(coarse.first == Approx(fine.first).margin(1e-9));
  CHECK(fine.second[0] == Approx(20 * kDeg).margin(1e-12));  // reached: 0.349 rad in 0.70 s
  CHECK(fine.second[1] == Approx(20 * kDeg).margin(1e-12));  // J2 at 0.25 rad/s: reached by 1.41 s
  for (std::size_t j = 0; j < 6; ++j) CHECK(coarse.second[j] == Approx(fine.second[j]).margin(1e-9));
}

TEST_CASE("mock command buffer: executed in order, when full the newest replaces the newest queued") {
  auto c = mock_config(115'200);
  c.max_speed = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  c.buffer_depth = 2;
  c.watchdog = 0;
  Bench b(c);
  b.mock.step(0);
  line::FrameBuffer f{};
  b.send(line::format_joint(f, 1, j1(10'000)), f);
  b.send(line::format_joint(f, 2, j1(-10'000)), f);
  b.send(line::format_joint(f, 3, j1(30'000)), f);  // buffer full: replaces −10°
  b.mock.step(0);
  b.step_to(30 * kMs, 100 * kUs);
  CHECK(b.mock.stats().buffer_overwrites == 1);
  CHECK(b.mock.flags() & line::flag::kBufferFull);
  CHECK(b.mock.queued_targets() == 2);
  b.step_to(2 * vf2::hal::kNsPerSec, 1 * kMs);
  CHECK(b.mock.q()[0] == Approx(30 * kDeg).margin(1e-12));  // never went to −10°
  CHECK(b.mock.queued_targets() == 0);
  CHECK_FALSE(b.mock.flags() & line::flag::kMoving);
}

TEST_CASE("mock watchdog trips at its own time whatever the step, and holds") {
  auto c = mock_config(115'200);
  c.max_speed = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  c.watchdog = 300 * kMs;
  auto run = [&](Nanoseconds dt) {
    Bench b(c);
    b.mock.step(0);
    line::FrameBuffer f{};
    b.send(line::format_joint(f, 7, j1(90'000)), f);
    b.mock.step(0);
    b.step_to(vf2::hal::kNsPerSec, dt);
    CHECK(b.mock.holding());
    CHECK(b.mock.stats().watchdog_holds == 1);
    const auto r = line::parse_frame(b.received());
    REQUIRE(r.ok());
    CHECK(r.frame.type == line::FrameType::Error);
    CHECK(r.frame.code == line::robot_code::kWatchdogHold);
    CHECK(r.frame.seq == 7);
    return b.mock.q()[0];
  };
  const double fine = run(10 * kUs);
  const double coarse = run(100 * kMs);
  // $J received at 66 bytes × 86.8 µs = 5.729 ms; watchdog 300 ms (+1 ns) later the servo stops;
  // it moved at 0.1 rad/s from 5.729 + 2.7 ms.
  CHECK(fine == Approx(0.1 * (0.005729 + 0.3 - 0.008429)).margin(1e-6));
  CHECK(coarse == Approx(fine).margin(1e-12));
}

TEST_CASE("mock drops malformed frames silently and counts them, deaf fault ignores valid ones") {
  Bench b(mock_config(115'200));
  b.mock.step(0);
  b.send("$Q,00001*4D\r");  // bad checksum
  b.send("$Q,00001*4C");    // no CR: restarted by the next '$'
  b.send("$Z,00001*47\r");  // unknown type (checksum right)
  b.send("$Q,00002*4F\r");  // good
  b.mock.step(0);
  b.step_to(50 * kMs, 100 * kUs);
  CHECK(b.mock.stats().checksum_errors == 1);
  CHECK(b.mock.stats().parse_errors == 2);  // checksum + unknown type; the truncated one never completed
  CHECK(b.mock.stats().queries == 1);
  const auto r = line::parse_frame(b.received());
  REQUIRE(r.ok());
  CHECK(r.frame.seq == 2);
  b.mock.ignore_next_requests(1);
  b.send("$Q,00003*4E\r");
  b.step_to(100 * kMs, 100 * kUs);
  CHECK(b.received().empty());
  CHECK(b.mock.stats().requests_ignored == 1);
}
