// DensoLink ↔ MockDenso over the in-memory pipe on the lockstep clock: the exchange cycles against
// the wire-time formula, the thesis's open-loop buffering delay, and every fault the link must survive.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "rig.hpp"

using namespace denso_test;
using vf2::config::RobotLinkMode;
using vf2::hal::LinkHealth;
using vf2::hal::LinkResult;
namespace line = vf2::hal::line;

namespace {
vf2::hal::ArmJoints joints_deg(double j1, double j2 = 0, double j3 = 0, double j4 = 0, double j5 = 0, double j6 = 0) {
  return {j1 * kDeg, j2 * kDeg, j3 * kDeg, j4 * kDeg, j5 * kDeg, j6 * kDeg};
}
double ms(Nanoseconds t) { return static_cast<double>(t) * 1e-6; }
}  // namespace

TEST_CASE("closed loop in lockstep: cycle = wire time of $J+$Q+$S + response time, at 115200 and 38400") {
  for (std::uint32_t baud : {115'200u, 38'400u}) {
    CAPTURE(baud);
    Rig rig(link_config(baud, RobotLinkMode::ClosedLoop, 0.001), mock_config(baud));
    REQUIRE(rig.link.activate(0) == LinkResult::Ok);
    REQUIRE(rig.link.set_target(joints_deg(10, -5, 20, 0, 15, -30)) == LinkResult::Ok);
    // Independent figure: (66 + 12 + 71) bytes × 10 bits / baud + 2.7 ms.
    const double expected_ms = 149.0 * 10.0 / baud * 1e3 + 2.7;
    CHECK(ms(rig.link.expected_cycle()) == Approx(expected_ms).margin(1e-5));

    double sum_ms = 0;
    std::uint64_t seen = 0;
    double max_ms = 0;
    rig.run_until(2 * vf2::hal::kNsPerSec, 10 * kUs, [&] {
      if (rig.link.feedback().count != seen) {
        seen = rig.link.feedback().count;
        if (seen == 1) return;  // the first exchange also carries the $V (speed override)
        sum_ms += ms(rig.link.feedback().cycle_time);
        max_ms = std::max(max_ms, ms(rig.link.feedback().cycle_time));
      }
    });
    REQUIRE(seen > 10);
    const double mean_ms = sum_ms / static_cast<double>(seen - 1);
    std::printf("closed loop lockstep @%u baud: expected %.3f ms, measured mean %.3f ms, max %.3f ms over %llu cycles\n",
                baud, expected_ms, mean_ms, max_ms, static_cast<unsigned long long>(seen));
    CHECK(mean_ms == Approx(expected_ms).epsilon(0.10));  // the criterion
    CHECK(mean_ms == Approx(expected_ms).margin(0.03));   // lockstep: only the 10 µs step quantises it
    CHECK(max_ms == Approx(expected_ms).margin(0.03));
    // Back to back: the number of exchanges in 2 s is 2 s / cycle.
    CHECK(static_cast<double>(seen) == Approx(2000.0 / expected_ms).margin(2.0));
    // The measured joints came back in rad and match the target the servo reached.
    const auto& q = rig.link.feedback().q;
    CHECK(q[0] == Approx(10 * kDeg).margin(1e-5));
    CHECK(q[5] == Approx(-30 * kDeg).margin(1e-5));
    CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
    const auto& c = rig.link.counters();
    CHECK(c.reply_timeouts == 0);
    CHECK(c.checksum_errors == 0);
    CHECK(c.malformed_frames == 0);
    CHECK(c.garbage_bytes == 0);
    CHECK(rig.mock.stats().parse_errors == 0);
  }
}

TEST_CASE("open loop in lockstep: $J every period, each taken in wire time + response time") {
  for (std::uint32_t baud : {115'200u, 38'400u}) {
    CAPTURE(baud);
    const double period_s = baud == 115'200 ? 0.010 : 0.025;  // a $J takes 5.7 ms / 17.2 ms on the wire
    auto lc = link_config(baud, RobotLinkMode::OpenLoop, period_s);
    lc.heartbeat_period_s = 0.0;  // pure streaming, as in the thesis
    Rig rig(lc, mock_config(baud));
    REQUIRE(rig.link.activate(0) == LinkResult::Ok);
    REQUIRE(rig.link.set_target(joints_deg(1)) == LinkResult::Ok);
    const double expected_ms = 66.0 * 10.0 / baud * 1e3 + 2.7;
    CHECK(ms(rig.link.expected_cycle()) == Approx(expected_ms).margin(1e-5));
    double sum_ms = 0;
    int n = 0;
    std::uint32_t last_seq = 0;
    rig.run_until(vf2::hal::kNsPerSec, 10 * kUs, [&] {
      const auto& lc2 = rig.mock.last_command();
      if (lc2.seq != last_seq) {
        const bool first = last_seq == 0;  // it queued behind the $V on the line
        last_seq = lc2.seq;
        if (first) return;
        sum_ms += ms(lc2.accepted - lc2.first_byte_seen);
        ++n;
      }
    });
    const double mean_ms = sum_ms / n;
    std::printf("open loop lockstep @%u baud: expected %.3f ms, measured %.3f ms per command, %d commands\n", baud,
                expected_ms, mean_ms, n);
    CHECK(mean_ms == Approx(expected_ms).epsilon(0.10));
    CHECK(mean_ms == Approx(expected_ms).margin(0.02));
    CHECK(static_cast<double>(rig.mock.stats().joint_commands) == Approx(1.0 / period_s).margin(1.0));
    CHECK(rig.link.counters().send_overruns == 0);
    CHECK(rig.mock.stats().queries == 0);
    CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);  // unsupervised: nothing to judge by
  }
}

TEST_CASE("open loop faster than the line: overruns are counted, nothing piles up") {
  auto lc = link_config(38'400, RobotLinkMode::OpenLoop, 0.010);  // $J needs 17.2 ms at 38400
  lc.heartbeat_period_s = 0.0;
  Rig rig(lc, mock_config(38'400));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  REQUIRE(rig.link.set_target(joints_deg(1)) == LinkResult::Ok);
  rig.run_for(vf2::hal::kNsPerSec);
  // The pipe accepts bytes at once, so the host writes every period; it is the robot's line model
  // that takes 17.2 ms per command: it receives at most 1 s / 17.2 ms of them, the rest wait.
  CHECK(rig.mock.stats().joint_commands <= 59);
  CHECK(rig.mock.stats().parse_errors == 0);
}

TEST_CASE("open loop reproduces the buffering delay of thesis 4.5.3.1, closed loop keeps it constant") {
  // Virtual robot: J1 ramps at 20 deg/s for 2 s. Real robot: 20 deg/s max × 25 % override = 5 deg/s.
  auto mc = mock_config(115'200);
  mc.max_speed = {20 * kDeg, 20 * kDeg, 20 * kDeg, 20 * kDeg, 20 * kDeg, 20 * kDeg};
  mc.buffer_depth = 4096;
  auto lc = link_config(115'200, RobotLinkMode::OpenLoop, 0.020);
  lc.speed_override = 0.25;
  Rig rig(lc, mc);
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  double virt_reach_5 = -1, virt_reach_10 = -1, real_reach_5 = -1, real_reach_10 = -1;
  rig.run_until(5 * vf2::hal::kNsPerSec, 100 * kUs, [&] {
    const double t = static_cast<double>(rig.now) * 1e-9;
    const double virt_deg = std::min(20.0 * t, 40.0);
    (void)rig.link.set_target(joints_deg(virt_deg));
    if (virt_reach_5 < 0 && virt_deg >= 5) virt_reach_5 = t;
    if (virt_reach_10 < 0 && virt_deg >= 10) virt_reach_10 = t;
    const double real_deg = rig.mock.q()[0] / kDeg;
    if (real_reach_5 < 0 && real_deg >= 5 - 1e-6) real_reach_5 = t;
    if (real_reach_10 < 0 && real_deg >= 10 - 1e-6) real_reach_10 = t;
  });
  REQUIRE(real_reach_10 > 0);
  CHECK(rig.mock.speed_override() == Approx(0.25));
  const double delay_5 = real_reach_5 - virt_reach_5;
  const double delay_10 = real_reach_10 - virt_reach_10;
  std::printf("open-loop delay: %.3f s at 5 deg, %.3f s at 10 deg\n", delay_5, delay_10);
  // θ/5 − θ/20 = 0.15 s per degree, plus the command latency and up to one period of quantisation.
  CHECK(delay_5 == Approx(0.75).margin(0.04));
  CHECK(delay_10 == Approx(1.50).margin(0.04));
  CHECK(rig.mock.stats().buffer_overwrites == 0);

  // Closed loop, the runtime re-seating the virtual robot on the measured joints (thesis 4.5.3.2):
  // the virtual robot can only be one step ahead, so the delay stays constant.
  mc.buffer_depth = 1;
  Rig cl(link_config(115'200, RobotLinkMode::ClosedLoop, 0.001), mc);
  REQUIRE(cl.link.set_speed_override(0.25) == LinkResult::Ok);
  REQUIRE(cl.link.activate(0) == LinkResult::Ok);
  double virt = 0;
  std::uint64_t seen = 0;
  Nanoseconds last = 0;
  double cl_virt_5 = -1, cl_virt_10 = -1, cl_real_5 = -1, cl_real_10 = -1;
  cl.run_until(4 * vf2::hal::kNsPerSec, 100 * kUs, [&] {
    const auto& fb = cl.link.feedback();
    if (fb.count != seen) {
      seen = fb.count;
      const double dt = static_cast<double>(cl.now - last) * 1e-9;
      last = cl.now;
      virt = std::min(fb.q[0] / kDeg + 20.0 * dt, 40.0);  // re-seat on measured, then advance
      (void)cl.link.set_target(joints_deg(virt));
    }
    const double t = static_cast<double>(cl.now) * 1e-9;
    if (cl_virt_5 < 0 && virt >= 5) cl_virt_5 = t;
    if (cl_virt_10 < 0 && virt >= 10) cl_virt_10 = t;
    const double real_deg = cl.mock.q()[0] / kDeg;
    if (cl_real_5 < 0 && real_deg >= 5 - 1e-6) cl_real_5 = t;
    if (cl_real_10 < 0 && real_deg >= 10 - 1e-6) cl_real_10 = t;
  });
  REQUIRE(cl_real_10 > 0);
  const double cl_delay_5 = cl_real_5 - cl_virt_5;
  const double cl_delay_10 = cl_real_10 - cl_virt_10;
  std::printf("closed-loop delay: %.3f s at 5 deg, %.3f s at 10 deg\n", cl_delay_5, cl_delay_10);
  CHECK(cl_delay_5 < 0.1);
  CHECK(std::abs(cl_delay_10 - cl_delay_5) < 0.02);
}

TEST_CASE("a lost reply times out once and the exchange carries on") {
  Rig rig(link_config(115'200, RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  const auto before = rig.link.feedback().count;
  rig.mock.drop_next_replies(1);
  rig.run_for(200 * kMs);
  CHECK(rig.link.counters().reply_timeouts == 1);
  CHECK(rig.link.counters().stale_replies == 0);
  CHECK(rig.link.feedback().count > before + 3);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
  // The timeout derived from the line: 1.5 × 15.634 ms + 5 ms.
  CHECK(ms(rig.link.reply_timeout()) == Approx(1.5 * 15.634 + 5).margin(0.01));
}

TEST_CASE("a late reply is recognised by its sequence number as stale, not used") {
  Rig rig(link_config(115'200, RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  rig.mock.delay_next_replies(1, rig.link.reply_timeout() + 5 * kMs);
  const std::uint32_t seq_before = rig.link.feedback().seq;
  rig.run_for(300 * kMs);
  CHECK(rig.link.counters().reply_timeouts == 1);
  CHECK(rig.link.counters().stale_replies == 1);
  CHECK(line::seq_older(seq_before, rig.link.feedback().seq));
}

TEST_CASE("corrupt, truncated and garbage bytes are counted and the link recovers") {
  Rig rig(link_config(115'200, RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  rig.mock.corrupt_next_replies(1);
  rig.run_for(100 * kMs);
  CHECK(rig.link.counters().checksum_errors == 1);
  CHECK(rig.link.counters().reply_timeouts == 1);
  rig.mock.truncate_next_replies(1, 30);
  rig.run_for(100 * kMs);
  CHECK(rig.link.counters().malformed_frames == 1);
  CHECK(rig.link.counters().reply_timeouts == 2);
  const std::string noise = "noise\x01\xff";
  rig.mock.send_garbage(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(noise.data()), noise.size()));
  rig.run_for(100 * kMs);
  CHECK(rig.link.counters().garbage_bytes == 7);
  // A well-formed frame of a host→robot type coming back (a loopback plug) is unexpected.
  const std::string echo = "$Q,00001*4C\r";
  rig.mock.send_garbage(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(echo.data()), echo.size()));
  rig.run_for(100 * kMs);
  CHECK(rig.link.counters().unexpected_frames == 1);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
  const auto count = rig.link.feedback().count;
  rig.run_for(100 * kMs);
  CHECK(rig.link.feedback().count > count);
}

TEST_CASE("a controller error code reaches the runtime: $E, error flag, unhealthy until cleared") {
  Rig rig(link_config(38'400, RobotLinkMode::ClosedLoop, 0.001), mock_config(38'400));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  REQUIRE(rig.link.set_target(joints_deg(30)) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
  rig.mock.inject_controller_error(line::robot_code::kJ1SpeedLimitOver);
  rig.run_for(150 * kMs);
  CHECK(rig.link.last_robot_error() == 0x84204051u);
  CHECK(rig.link.counters().robot_errors == 1);
  CHECK(rig.link.feedback().status.error);
  CHECK(rig.link.health(rig.now) == LinkHealth::RobotError);
  const double j1_at_error = rig.mock.q()[0];
  rig.run_for(200 * kMs);
  CHECK(rig.mock.q()[0] == j1_at_error);  // the servo stopped
  rig.mock.clear_error();
  rig.run_for(100 * kMs);
  CHECK_FALSE(rig.link.feedback().status.error);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
  CHECK(rig.link.last_robot_error() == 0x84204051u);  // still reported until the next activate()

  rig.mock.set_estop(true);
  rig.run_for(100 * kMs);
  CHECK(rig.link.feedback().status.estop);
  CHECK_FALSE(rig.link.feedback().status.servo_on);
  CHECK(rig.link.health(rig.now) == LinkHealth::RobotError);
}

// The error is a state, not an edge: it is read from the flags of every $S (issue 16). A $E lost on the
// line still faults on the next $S; a second error while in error keeps it until the controller clears.
TEST_CASE("the robot's error state comes from every $S: a lost $E still reads as error, until the controller clears") {
  Rig rig(link_config(38'400, RobotLinkMode::ClosedLoop, 0.001), mock_config(38'400));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  REQUIRE(rig.link.health(rig.now) == LinkHealth::Healthy);
  rig.mock.drop_next_replies(1);  // the $E is the next frame the robot sends: lost
  rig.mock.inject_controller_error(line::robot_code::kJ1SpeedLimitOver);
  rig.run_for(150 * kMs);
  CHECK(rig.link.counters().robot_errors == 0);  // no $E arrived
  CHECK(rig.link.last_robot_error() == 0);
  CHECK(rig.link.feedback().status.error);
  CHECK(rig.link.health(rig.now) == LinkHealth::RobotError);
  rig.mock.inject_controller_error(line::robot_code::kJ1SpeedLimitOver + 1);  // a second one while in error
  rig.run_for(500 * kMs);
  CHECK(rig.link.counters().robot_errors == 1);
  CHECK(rig.link.last_robot_error() == 0x84204052u);
  CHECK(rig.link.health(rig.now) == LinkHealth::RobotError);  // many $S later: still the state
  rig.mock.clear_error();
  rig.run_for(100 * kMs);
  CHECK_FALSE(rig.link.feedback().status.error);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
}

TEST_CASE("a target outside the robot's joint range is refused by the robot with its own code") {
  Rig rig(link_config(115'200, RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  REQUIRE(rig.link.set_target(joints_deg(175)) == LinkResult::Ok);  // J1 limit is ±170°
  rig.run_for(50 * kMs);
  CHECK(rig.link.last_robot_error() == line::robot_code::kTargetOutOfRange);
  CHECK(rig.mock.stats().rejected_targets > 0);
  CHECK(rig.mock.q()[0] == 0.0);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);  // a refused command is not a fault
  // What the wire cannot carry never leaves the host.
  CHECK(rig.link.set_target(joints_deg(400)) == LinkResult::OutOfRange);
  CHECK(rig.link.set_target(joints_deg(std::nan(""))) == LinkResult::InvalidArgument);
  CHECK(rig.link.set_speed_override(0.0) == LinkResult::InvalidArgument);
  CHECK(rig.link.set_speed_override(1.5) == LinkResult::InvalidArgument);
}

TEST_CASE("a silent robot makes the link unhealthy and holds, the hold stays latched until resume") {
  Rig rig(link_config(115'200, RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  REQUIRE(rig.link.set_target(joints_deg(5)) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  REQUIRE(rig.link.health(rig.now) == LinkHealth::Healthy);
  rig.mock.silence_until(rig.now + 600 * kMs);
  Nanoseconds unhealthy_at = 0;
  const Nanoseconds silent_from = rig.now;
  rig.run_until(rig.now + 400 * kMs, 10 * kUs, [&] {
    if (unhealthy_at == 0 && rig.link.health(rig.now) == LinkHealth::Silent) unhealthy_at = rig.now;
  });
  REQUIRE(unhealthy_at > 0);
  // Silence is declared within the silence timeout (250 ms) of the last good frame.
  CHECK(ms(unhealthy_at - silent_from) <= 250.0 + 16.0);
  CHECK(ms(unhealthy_at - silent_from) >= 250.0 - 16.0);
  CHECK(rig.link.holding());
  rig.run_for(400 * kMs);  // silence ends at +600 ms
  CHECK(rig.mock.stats().holds >= 1);  // the robot heard the $H
  CHECK(rig.mock.holding());
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);  // replies are back…
  CHECK(rig.link.holding());                               // …but the hold is latched
  const auto commands = rig.mock.stats().joint_commands;
  rig.run_for(100 * kMs);
  CHECK(rig.mock.stats().joint_commands == commands);  // no $J while holding; $Q keeps the state fresh
  rig.link.resume(rig.now);
  rig.run_for(100 * kMs);
  CHECK(rig.mock.stats().joint_commands > commands);
  CHECK_FALSE(rig.mock.holding());
}

TEST_CASE("open loop with heartbeat detects silence, the robot program's watchdog holds an unplugged robot") {
  auto lc = link_config(38'400, RobotLinkMode::OpenLoop, 0.025);
  lc.heartbeat_period_s = 0.1;
  auto mc = mock_config(38'400);
  mc.watchdog = 300 * kMs;
  Rig rig(lc, mc);
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  REQUIRE(rig.link.set_target(joints_deg(2)) == LinkResult::Ok);
  rig.run_for(500 * kMs);
  CHECK(rig.mock.stats().queries >= 4);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
  CHECK(rig.link.counters().reply_timeouts == 0);
  rig.mock.unplug_until(rig.now + 1000 * kMs);
  rig.run_for(600 * kMs);
  CHECK(rig.link.health(rig.now) == LinkHealth::Silent);
  CHECK(rig.link.holding());
  CHECK(rig.mock.holding());
  CHECK(rig.mock.stats().watchdog_holds == 1);
}

TEST_CASE("a pulled cable (stream disconnect) is reported, retried, and recovered") {
  auto lc = link_config(115'200, RobotLinkMode::ClosedLoop, 0.001);
  lc.reconnect_interval_s = 0.2;
  Rig rig(lc, mock_config(115'200));
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  rig.pipe.set_connected(false);
  rig.run_for(50 * kMs);
  CHECK(rig.link.health(rig.now) == LinkHealth::Disconnected);
  CHECK(rig.link.counters().disconnects == 1);
  CHECK(rig.link.holding());
  rig.run_for(500 * kMs);  // reopening fails while the cable is out
  CHECK(rig.link.counters().reconnects == 0);
  rig.pipe.set_connected(true);
  rig.run_for(300 * kMs);
  CHECK(rig.link.counters().reconnects == 1);
  CHECK(rig.link.health(rig.now) == LinkHealth::Healthy);
  CHECK(rig.link.holding());  // latched until the runtime re-seats and resumes
}

TEST_CASE("speed override and hold reach the robot, deactivate sends a hold") {
  Rig rig(link_config(115'200, RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.set_speed_override(0.5) == LinkResult::Ok);
  REQUIRE(rig.link.activate(0) == LinkResult::Ok);
  rig.run_for(50 * kMs);
  CHECK(rig.mock.speed_override() == Approx(0.5));
  REQUIRE(rig.link.set_speed_override(0.25) == LinkResult::Ok);
  rig.run_for(50 * kMs);
  CHECK(rig.mock.speed_override() == Approx(0.25));
  CHECK(rig.mock.stats().speed_changes == 2);
  REQUIRE(rig.link.set_target(joints_deg(90)) == LinkResult::Ok);
  rig.run_for(100 * kMs);
  CHECK(rig.mock.flags() & line::flag::kMoving);
  rig.link.hold(rig.now);
  rig.run_for(50 * kMs);
  CHECK(rig.mock.holding());
  CHECK(rig.link.feedback().status.holding);
  const double j1 = rig.mock.q()[0];
  rig.run_for(100 * kMs);
  CHECK(rig.mock.q()[0] == j1);
  rig.link.deactivate(rig.now);
  CHECK_FALSE(rig.link.active());
  CHECK(rig.link.health(rig.now) == LinkHealth::Inactive);
  rig.run_for(50 * kMs);
  CHECK(rig.mock.stats().holds == 2);
}

TEST_CASE("lockstep runs are deterministic: same inputs, identical bytes and results") {
  auto run = [] {
    Rig rig(link_config(38'400, RobotLinkMode::ClosedLoop, 0.001), mock_config(38'400));
    (void)rig.link.activate(0);
    rig.run_until(vf2::hal::kNsPerSec, 50 * kUs, [&] {
      (void)rig.link.set_target(joints_deg(10.0 * static_cast<double>(rig.now) * 1e-9));
    });
    rig.mock.drop_next_replies(2);
    rig.run_for(200 * kMs, 50 * kUs);
    return std::make_tuple(rig.link.feedback().q, rig.link.feedback().count, rig.link.counters().bytes_sent,
                           rig.link.counters().reply_timeouts, rig.mock.q());
  };
  CHECK(run() == run());
}
