// DensoLink over a real pseudo-terminal pair with the termios backend, in real time; MockDenso runs
// in its own thread on the master side. The machine is shared and noisy, so the measured cycle is
// recorded and printed, and checked only against a loose sanity bound; the exact criterion (within
// 10 % of wire time + response time) is asserted in lockstep (test_denso_lockstep.cpp).
#include <catch2/catch.hpp>

#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/drivers/serial/serial_factory.hpp"
#include "vf2/drivers/serial/termios_stream.hpp"
#include "vf2/mocks/mock_denso.hpp"

using vf2::hal::Nanoseconds;
namespace serial = vf2::drivers::serial;

namespace {
Nanoseconds steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct PtyPair {
  PtyPair() {
    termios raw{};
    ::cfmakeraw(&raw);  // raw from the start: no echo, no CR→NL, before either side is opened
    char name[128] = {};
    REQUIRE(::openpty(&master, &slave, name, &raw, nullptr) == 0);
    slave_name = name;
  }
  ~PtyPair() {
    if (slave >= 0) ::close(slave);
  }
  int master = -1;
  int slave = -1;  // kept open so the pair lives while the host opens and closes its own descriptor
  std::string slave_name;
};

// Runs the mock on the master side in a thread until stopped.
class MockThread {
 public:
  MockThread(int master_fd, vf2::mocks::MockDensoConfig cfg)
      : stream_(serial::TermiosStream::adopt(master_fd, "pty master")), mock_(*stream_, cfg) {
    thread_ = std::thread([this] {
      while (!stop_.load(std::memory_order_relaxed)) {
        // Wait (≤ 100 µs) for input first and read the clock right after, so that bytes are stamped
        // close to when they arrived; the mock's line model starts from that stamp.
        pollfd p{stream_->fd(), POLLIN, 0};
        const timespec wait{0, 100'000};
        (void)::ppoll(&p, 1, &wait, nullptr);
        mock_.step(steady_now());
      }
    });
  }
  ~MockThread() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  // Only after stop().
  const vf2::mocks::MockDenso& mock() const { return mock_; }

 private:
  std::unique_ptr<serial::TermiosStream> stream_;
  vf2::mocks::MockDenso mock_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct CycleStats {
  double mean_ms = 0, min_ms = 1e9, max_ms = 0;
  std::uint64_t n = 0;
};

CycleStats run_closed_loop(std::uint32_t baud, std::uint64_t cycles, vf2::drivers::denso::DensoLink& link) {
  CycleStats s;
  const Nanoseconds t0 = steady_now();
  REQUIRE(link.activate(t0) == vf2::hal::LinkResult::Ok);
  REQUIRE(link.set_target({0.1, -0.1, 0.2, 0.0, 0.3, -0.2}) == vf2::hal::LinkResult::Ok);
  std::uint64_t seen = 0;
  double sum = 0;
  const Nanoseconds give_up = t0 + 10 * vf2::hal::kNsPerSec;
  while (seen < cycles + 2 && steady_now() < give_up) {
    link.poll(steady_now());
    const auto& fb = link.feedback();
    if (fb.count != seen) {
      seen = fb.count;
      if (seen > 2) {  // the first exchanges also carry the $V; skip them
        const double c = static_cast<double>(fb.cycle_time) * 1e-6;
        sum += c;
        s.min_ms = std::min(s.min_ms, c);
        s.max_ms = std::max(s.max_ms, c);
        ++s.n;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  s.mean_ms = s.n ? sum / static_cast<double>(s.n) : 0.0;
  (void)baud;
  return s;
}
}  // namespace

TEST_CASE("closed loop over a real pty in real time at 115200 and 38400 (termios backend, mock in a thread)") {
  for (std::uint32_t baud : {115'200u, 38'400u}) {
    CAPTURE(baud);
    PtyPair pty;
    REQUIRE(serial::is_pseudo_terminal(pty.slave_name));
    vf2::config::RobotLinkConfig lc;
    lc.port = pty.slave_name;
    lc.baud = baud;
    lc.mode = vf2::config::RobotLinkMode::ClosedLoop;
    lc.period_s = 0.001;
    lc.speed_override = 1.0;
    auto stream = serial::make_serial_stream(lc.port, lc.baud, vf2::config::SerialBackend::Auto);
    REQUIRE(dynamic_cast<serial::TermiosStream*>(stream.get()) != nullptr);  // auto picked termios for a pty
    vf2::mocks::MockDensoConfig mc;
    mc.baud = baud;
    MockThread robot(pty.master, mc);
    vf2::drivers::denso::DensoLink link(*stream, lc);
    const std::uint64_t cycles = baud == 115'200 ? 40 : 20;
    const CycleStats s = run_closed_loop(baud, cycles, link);
    const double expected_ms = static_cast<double>(link.expected_cycle()) * 1e-6;
    const auto counters = link.counters();
    link.deactivate(steady_now());
    robot.stop();
    std::printf("closed loop over pty @%u baud: expected %.3f ms; measured mean %.3f ms (min %.3f, max %.3f) over "
                "%llu cycles; timeouts %llu\n",
                baud, expected_ms, s.mean_ms, s.min_ms, s.max_ms, static_cast<unsigned long long>(s.n),
                static_cast<unsigned long long>(counters.reply_timeouts));
    INFO("cycles " << s.n << ", mean " << s.mean_ms << " ms, min " << s.min_ms << " ms, max " << s.max_ms
                   << " ms; timeouts " << counters.reply_timeouts << ", stale " << counters.stale_replies
                   << ", checksum " << counters.checksum_errors << ", malformed " << counters.malformed_frames
                   << "; mock parse errors " << robot.mock().stats().parse_errors << ", watchdog holds "
                   << robot.mock().stats().watchdog_holds);
    REQUIRE(s.n >= cycles);
    // Sanity only. The mock paces the line, but a thread preempted between reading the clock and
    // reading the pty stamps bytes with a stale time, so single cycles can come out shorter, and a
    // loaded machine makes them longer.
    CHECK(s.min_ms >= 0.5 * expected_ms);
    CHECK(s.mean_ms <= 3.0 * expected_ms);
    CHECK(counters.checksum_errors == 0);
    CHECK(counters.malformed_frames == 0);
    CHECK(robot.mock().stats().parse_errors == 0);
    CHECK(robot.mock().q()[0] == Approx(0.1).margin(1e-4));
  }
}

TEST_CASE("open loop over a real pty in real time: the robot receives the stream, latency recorded") {
  PtyPair pty;
  vf2::config::RobotLinkConfig lc;
  lc.port = pty.slave_name;
  lc.baud = 115'200;
  lc.mode = vf2::config::RobotLinkMode::OpenLoop;
  lc.period_s = 0.010;
  lc.heartbeat_period_s = 0.1;
  serial::TermiosStream stream(lc.port, lc.baud);
  vf2::mocks::MockDensoConfig mc;
  MockThread robot(pty.master, mc);
  vf2::drivers::denso::DensoLink link(stream, lc);
  const Nanoseconds t0 = steady_now();
  REQUIRE(link.activate(t0) == vf2::hal::LinkResult::Ok);
  REQUIRE(link.set_target({0.05, 0, 0, 0, 0, 0}) == vf2::hal::LinkResult::Ok);
  while (steady_now() < t0 + 500 * vf2::hal::kNsPerMs) {
    link.poll(steady_now());
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  const auto health = link.health(steady_now());
  link.deactivate(steady_now());
  robot.stop();
  const auto& st = robot.mock().stats();
  const auto& last = robot.mock().last_command();
  std::printf("open loop over pty @115200: %llu commands in 0.5 s; last command seen→accepted %.3f ms (wire + "
              "response = %.3f ms)\n",
              static_cast<unsigned long long>(st.joint_commands),
              static_cast<double>(last.accepted - last.first_byte_seen) * 1e-6,
              static_cast<double>(link.expected_cycle()) * 1e-6);
  CHECK(st.joint_commands >= 25);  // 50 at the nominal period; the loaded machine may lose some
  CHECK(st.joint_commands <= 51);
  CHECK(st.queries >= 3);
  CHECK(st.parse_errors == 0);
  CHECK(health == vf2::hal::LinkHealth::Healthy);
}
