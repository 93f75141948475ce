// DensoLink through a socat-bridged pair of pseudo-terminals (the setup a technician uses to put a
// tap or a remote serial server between host and robot): the host opens socat's link= path with the
// auto backend (which must pick termios), the mock opens the other end; closed loop in real time.
#include <catch2/catch.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/drivers/serial/serial_factory.hpp"
#include "vf2/drivers/serial/termios_stream.hpp"
#include "vf2/mocks/mock_denso.hpp"

extern char** environ;

namespace {
using vf2::hal::Nanoseconds;
Nanoseconds steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

// socat as a child process, stopped (by its own pid) when the test ends.
struct Socat {
  Socat(const std::string& a, const std::string& b) {
    const std::string pa = "pty,raw,echo=0,link=" + a;
    const std::string pb = "pty,raw,echo=0,link=" + b;
    std::string prog = "socat";
    char* argv[] = {prog.data(), const_cast<char*>(pa.c_str()), const_cast<char*>(pb.c_str()), nullptr};
    started = ::posix_spawnp(&pid, "socat", nullptr, nullptr, argv, environ) == 0;
  }
  ~Socat() {
    if (started) {
      ::kill(pid, SIGTERM);
      int status = 0;
      ::waitpid(pid, &status, 0);
    }
  }
  pid_t pid = -1;
  bool started = false;
};
}  // namespace

TEST_CASE("closed loop through a socat-bridged pty pair, auto backend picks termios") {
  const std::string a = "/tmp/vf2-denso-socat-host-" + std::to_string(::getpid());
  const std::string b = "/tmp/vf2-denso-socat-robot-" + std::to_string(::getpid());
  Socat socat(a, b);
  if (!socat.started) {
    WARN("socat not available: socat-bridged link not tested");
    return;
  }
  for (int i = 0; i < 200 && !(exists(a) && exists(b)); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(exists(a));
  REQUIRE(exists(b));
  REQUIRE(vf2::drivers::serial::is_pseudo_terminal(a));

  vf2::config::RobotLinkConfig lc;
  lc.port = a;
  lc.baud = 115'200;
  lc.mode = vf2::config::RobotLinkMode::ClosedLoop;
  lc.period_s = 0.001;
  auto host = vf2::drivers::serial::make_serial_stream(lc.port, lc.baud, vf2::config::SerialBackend::Auto);
  REQUIRE(dynamic_cast<vf2::drivers::serial::TermiosStream*>(host.get()) != nullptr);
  vf2::drivers::serial::TermiosStream robot_end(b, lc.baud);
  REQUIRE(robot_end.open() == vf2::hal::StreamError::Ok);

  vf2::mocks::MockDensoConfig mc;
  mc.baud = lc.baud;
  vf2::mocks::MockDenso mock(robot_end, mc);
  std::atomic<bool> stop{false};
  std::thread robot([&] {
    while (!stop.load(std::memory_order_relaxed)) {
      mock.step(steady_now());
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  });

  vf2::drivers::denso::DensoLink link(*host, lc);
  const Nanoseconds t0 = steady_now();
  REQUIRE(link.activate(t0) == vf2::hal::LinkResult::Ok);
  REQUIRE(link.set_target({0.2, 0, 0, 0, 0, 0}) == vf2::hal::LinkResult::Ok);
  double sum = 0;
  std::uint64_t seen = 0, n = 0;
  while (n < 20 && steady_now() < t0 + 10 * vf2::hal::kNsPerSec) {
    link.poll(steady_now());
    if (link.feedback().count != seen) {
      seen = link.feedback().count;
      if (seen > 2) {
        sum += static_cast<double>(link.feedback().cycle_time) * 1e-6;
        ++n;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  const auto counters = link.counters();
  const auto health = link.health(steady_now());
  link.deactivate(steady_now());
  stop = true;
  robot.join();
  std::printf("closed loop through socat @115200: expected %.3f ms, measured mean %.3f ms over %llu cycles\n",
              static_cast<double>(link.expected_cycle()) * 1e-6, n ? sum / static_cast<double>(n) : 0.0,
              static_cast<unsigned long long>(n));
  CHECK(n == 20);
  CHECK(health == vf2::hal::LinkHealth::Healthy);
  CHECK(counters.checksum_errors == 0);
  CHECK(counters.malformed_frames == 0);
  CHECK(mock.stats().parse_errors == 0);
  CHECK(mock.q()[0] == Approx(0.2).margin(1e-4));
}
