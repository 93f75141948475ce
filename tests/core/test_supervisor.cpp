// The safety supervisor: every transition from a table, e-stop gating within one tick in every
// state, and no recovery without an explicit reset.
#include <catch2/catch.hpp>

#include <functional>
#include <random>
#include <vector>

#include "vf2/core/supervisor.hpp"

using namespace vf2;
using S = SafetyState;
using R = SafetyReason;

namespace {

SupervisorInputs healthy() {
  SupervisorInputs in;
  in.config_valid = true;
  in.estop_ok = true;
  in.heartbeat_ok = true;
  in.haptic_ok = true;
  in.haptic_homed = true;
  in.robot_link_ok = true;
  in.enable_held = true;
  return in;
}

constexpr double kDt = 1e-3;

// Drives a fresh supervisor into `target` through the normal path.
Supervisor in_state(S target) {
  Supervisor sv;
  SupervisorInputs in = healthy();
  auto tick = [&](SupervisorInputs i) { (void)sv.step(i, kDt); };
  if (target == S::Boot) return sv;
  tick(in);  // → Configured
  if (target == S::Configured) return sv;
  if (target == S::EStopLatched) {
    SupervisorInputs e = in;
    e.estop_ok = false;
    tick(e);
    return sv;
  }
  if (target == S::Fault) {
    SupervisorInputs e = in;
    e.robot_error = 0x84204051u;
    tick(e);
    return sv;
  }
  tick(in);  // → Homing
  if (target == S::Homing) return sv;
  tick(in);  // → Ready
  if (target == S::Ready) return sv;
  SupervisorInputs r = in;
  if (target == S::PathFollow) {
    r.request_path = true;
    tick(r);
    return sv;
  }
  r.request_teleop = true;
  tick(r);  // → Teleop
  if (target == S::Teleop) return sv;
  if (target == S::Hold) {
    SupervisorInputs p = in;
    p.request_pause = true;
    tick(p);
    return sv;
  }
  SupervisorInputs e = in;  // Stopping
  e.estop_ok = false;
  tick(e);
  return sv;
}

struct Row {
  S from;
  const char* event;
  std::function<void(SupervisorInputs&)> apply;
  S to;
  R reason;
};

}  // namespace

TEST_CASE("The helper reaches every state", "[supervisor]") {
  for (S s : {S::Boot, S::Configured, S::Homing, S::Ready, S::Teleop, S::PathFollow, S::Hold, S::Stopping,
              S::EStopLatched, S::Fault}) {
    INFO(to_string(s));
    REQUIRE(in_state(s).state() == s);
  }
}

TEST_CASE("Every transition of the supervisor, table-driven", "[supervisor][table]") {
  const std::vector<Row> rows = {
      {S::Boot, "config valid", [](auto&) {}, S::Configured, R::ConfigValid},
      {S::Boot, "config invalid", [](auto& i) { i.config_valid = false; }, S::Fault, R::ConfigInvalid},
      {S::Boot, "e-stop ignored before configuration", [](auto& i) { i.estop_ok = false; }, S::Configured, R::ConfigValid},
      {S::Configured, "device present", [](auto&) {}, S::Homing, R::DevicePresent},
      {S::Configured, "no device waits", [](auto& i) { i.haptic_ok = false; }, S::Configured, R::ConfigValid},
      {S::Configured, "e-stop latches", [](auto& i) { i.estop_ok = false; }, S::EStopLatched, R::EStop},
      {S::Configured, "config invalid", [](auto& i) { i.config_valid = false; }, S::Fault, R::ConfigInvalid},
      {S::Homing, "homed", [](auto&) {}, S::Ready, R::Homed},
      {S::Homing, "not yet homed", [](auto& i) { i.haptic_homed = false; }, S::Homing, R::DevicePresent},
      {S::Homing, "robot link not up yet waits", [](auto& i) { i.robot_link_ok = false; }, S::Homing, R::DevicePresent},
      {S::Homing, "device lost", [](auto& i) { i.haptic_ok = false; }, S::Configured, R::HapticLost},
      {S::Homing, "heartbeat lost latches", [](auto& i) { i.heartbeat_ok = false; }, S::EStopLatched, R::HeartbeatLost},
      {S::Homing, "overruns", [](auto& i) { i.overrun_budget_exceeded = true; }, S::Fault, R::OverrunBudget},
      {S::Ready, "teleop request with enable", [](auto& i) { i.request_teleop = true; }, S::Teleop, R::OperatorRequest},
      {S::Ready, "teleop request without enable", [](auto& i) { i.request_teleop = true; i.enable_held = false; }, S::Ready, R::Homed},
      {S::Ready, "path request with enable", [](auto& i) { i.request_path = true; }, S::PathFollow, R::OperatorRequest},
      {S::Ready, "path request with stale path", [](auto& i) { i.request_path = true; i.command_stale = true; }, S::Ready, R::Homed},
      {S::Ready, "nothing happens by itself", [](auto&) {}, S::Ready, R::Homed},
      {S::Ready, "e-stop → category 1 stop", [](auto& i) { i.estop_ok = false; }, S::Stopping, R::EStop},
      {S::Ready, "robot link lost", [](auto& i) { i.robot_link_ok = false; }, S::Fault, R::RobotLinkLost},
      {S::Ready, "device lost → re-home", [](auto& i) { i.haptic_ok = false; }, S::Configured, R::HapticLost},
      {S::Teleop, "dead-man released", [](auto& i) { i.enable_held = false; }, S::Hold, R::EnableReleased},
      {S::Teleop, "pause", [](auto& i) { i.request_pause = true; }, S::Hold, R::PauseRequest},
      {S::Teleop, "stale command", [](auto& i) { i.command_stale = true; }, S::Hold, R::StaleCommand},
      {S::Teleop, "haptic lost", [](auto& i) { i.haptic_ok = false; }, S::Hold, R::HapticLost},
      {S::Teleop, "e-stop", [](auto& i) { i.estop_ok = false; }, S::Stopping, R::EStop},
      {S::Teleop, "heartbeat lost", [](auto& i) { i.heartbeat_ok = false; }, S::Stopping, R::HeartbeatLost},
      {S::Teleop, "overrun budget", [](auto& i) { i.overrun_budget_exceeded = true; }, S::Stopping, R::OverrunBudget},
      {S::Teleop, "stop request → category 1 stop", [](auto& i) { i.request_stop = true; }, S::Stopping, R::StopRequest},
      {S::Homing, "stop request latches", [](auto& i) { i.request_stop = true; }, S::EStopLatched, R::StopRequest},
      {S::Teleop, "robot error code", [](auto& i) { i.robot_error = 0x84204051u; }, S::Fault, R::RobotError},
      {S::Teleop, "robot link lost", [](auto& i) { i.robot_link_ok = false; }, S::Fault, R::RobotLinkLost},
      {S::Teleop, "config invalid", [](auto& i) { i.config_valid = false; }, S::Fault, R::ConfigInvalid},
      {S::PathFollow, "dead-man released", [](auto& i) { i.enable_held = false; }, S::Hold, R::EnableReleased},
      {S::PathFollow, "pause", [](auto& i) { i.request_pause = true; }, S::Hold, R::PauseRequest},
      {S::PathFollow, "e-stop", [](auto& i) { i.estop_ok = false; }, S::Stopping, R::EStop},
      {S::Hold, "resume with enable", [](auto& i) { i.request_resume = true; }, S::Teleop, R::OperatorRequest},
      {S::Hold, "resume without enable", [](auto& i) { i.request_resume = true; i.enable_held = false; }, S::Hold, R::PauseRequest},
      {S::Hold, "enable alone does not resume", [](auto&) {}, S::Hold, R::PauseRequest},
      {S::Hold, "reset → Ready", [](auto& i) { i.request_reset = true; }, S::Ready, R::Reset},
      {S::Hold, "e-stop", [](auto& i) { i.estop_ok = false; }, S::Stopping, R::EStop},
      {S::Stopping, "at rest → latched", [](auto& i) { i.estop_ok = false; i.robot_at_rest = true; }, S::EStopLatched, R::AtRest},
      {S::Stopping, "still moving", [](auto& i) { i.estop_ok = false; }, S::Stopping, R::EStop},
      {S::Stopping, "e-stop released does not cancel the stop", [](auto&) {}, S::Stopping, R::EStop},
      {S::Stopping, "robot link lost", [](auto& i) { i.robot_link_ok = false; }, S::Fault, R::RobotLinkLost},
      {S::EStopLatched, "release alone stays latched", [](auto&) {}, S::EStopLatched, R::EStop},
      {S::EStopLatched, "reset while pressed stays latched", [](auto& i) { i.estop_ok = false; i.request_reset = true; }, S::EStopLatched, R::EStop},
      {S::EStopLatched, "release + reset", [](auto& i) { i.request_reset = true; }, S::Configured, R::Reset},
      {S::Fault, "cause cleared, no reset", [](auto&) {}, S::Fault, R::RobotError},
      {S::Fault, "reset with cause present", [](auto& i) { i.request_reset = true; i.robot_error = 1; }, S::Fault, R::RobotError},
      {S::Fault, "reset with cause cleared", [](auto& i) { i.request_reset = true; }, S::Configured, R::Reset},
  };
  for (const Row& row : rows) {
    INFO(to_string(row.from) << " + " << row.event);
    Supervisor sv = in_state(row.from);
    SupervisorInputs in = healthy();
    row.apply(in);
    const SupervisorOutputs out = sv.step(in, kDt);
    REQUIRE(to_string(out.state) == std::string(to_string(row.to)));
    REQUIRE(to_string(out.reason) == std::string(to_string(row.reason)));
  }
}

TEST_CASE("Stopping drops drive enable after the stop timeout even if not at rest", "[supervisor]") {
  Supervisor sv = in_state(S::Stopping);
  SupervisorInputs in = healthy();
  int ticks = 0;
  while (sv.state() == S::Stopping && ticks < 5000) {
    const auto out = sv.step(in, kDt);
    ++ticks;
    if (out.state == S::Stopping) REQUIRE(out.drive_enable);
  }
  REQUIRE(sv.state() == S::EStopLatched);
  REQUIRE(sv.reason() == R::StopTimeout);
  REQUIRE(ticks == Approx(1000).margin(2));
}

TEST_CASE("Overruns beyond budget stop, then fault", "[supervisor]") {
  Supervisor sv = in_state(S::Teleop);
  SupervisorInputs in = healthy();
  in.overrun_budget_exceeded = true;
  REQUIRE(sv.step(in, kDt).state == S::Stopping);
  in.robot_at_rest = true;
  REQUIRE(sv.step(in, kDt).state == S::Fault);
}

TEST_CASE("Outputs per state are the safe ones", "[supervisor][gating]") {
  for (S s : {S::Boot, S::Configured, S::Homing, S::EStopLatched, S::Fault}) {
    Supervisor sv = in_state(s);
    SupervisorInputs in = healthy();
    in.haptic_ok = false;  // keep the state where it is
    in.request_reset = false;
    if (s == S::Boot) in.config_valid = false;
    if (s == S::EStopLatched) in.estop_ok = false;
    if (s == S::Fault) in.robot_error = 5;
    const auto o = sv.step(in, kDt);
    INFO(to_string(s) << " -> " << to_string(o.state));
    REQUIRE_FALSE(o.drive_enable);
    REQUIRE_FALSE(o.send_robot_command);
    REQUIRE_FALSE(o.haptic_force);
    REQUIRE_FALSE(o.blast_valve);
    REQUIRE_FALSE(o.motion_from_operator);
  }
  Supervisor t = in_state(S::Teleop);
  auto o = t.step(healthy(), kDt);
  REQUIRE(o.blast_valve);
  REQUIRE(o.haptic_force);
  REQUIRE(o.send_robot_command);
  REQUIRE(o.motion_from_operator);
  Supervisor h = in_state(S::Hold);
  o = h.step(healthy(), kDt);
  REQUIRE(o.robot_hold);
  REQUIRE(o.drive_enable);
  REQUIRE_FALSE(o.blast_valve);
  REQUIRE_FALSE(o.haptic_force);
}

TEST_CASE("An e-stop in any state gates all outputs within one tick (10,000 random ticks)", "[supervisor][gating]") {
  std::mt19937_64 rng(7);
  std::bernoulli_distribution coin(0.5), rare(0.02);
  Supervisor sv;
  int estops_seen = 0;
  std::array<int, 10> states_seen{};
  for (int t = 0; t < 10000; ++t) {
    SupervisorInputs in = healthy();
    in.enable_held = !rare(rng);
    in.haptic_homed = !rare(rng);
    in.request_teleop = coin(rng);
    in.request_path = rare(rng);
    in.request_pause = rare(rng);
    in.request_resume = coin(rng);
    in.request_reset = coin(rng);
    in.robot_at_rest = rare(rng);
    in.command_stale = rare(rng);
    const bool estop = std::uniform_int_distribution<int>(0, 99)(rng) < 3;
    in.estop_ok = !estop;
    const S before = sv.state();
    const auto o = sv.step(in, kDt);
    states_seen[static_cast<std::size_t>(before)]++;
    if (estop && before != S::Boot) {
      ++estops_seen;
      INFO("tick " << t << " from " << to_string(before) << " to " << to_string(o.state));
      REQUIRE_FALSE(o.blast_valve);
      REQUIRE_FALSE(o.haptic_force);
      REQUIRE_FALSE(o.motion_from_operator);
      REQUIRE((o.state == S::Stopping || o.state == S::EStopLatched || o.state == S::Fault));
      if (o.state != S::Stopping) {
        REQUIRE_FALSE(o.drive_enable);
        REQUIRE_FALSE(o.send_robot_command);
      }
    }
  }
  REQUIRE(estops_seen > 200);
  for (S s : {S::Configured, S::Homing, S::Ready, S::Teleop, S::Hold, S::Stopping, S::EStopLatched}) {
    INFO(to_string(s));
    REQUIRE(states_seen[static_cast<std::size_t>(s)] > 0);
  }
}

TEST_CASE("Nothing leaves EStopLatched without release and an explicit reset", "[supervisor][latch]") {
  std::mt19937_64 rng(11);
  std::bernoulli_distribution coin(0.5);
  for (int run = 0; run < 200; ++run) {
    Supervisor sv = in_state(S::EStopLatched);
    for (int t = 0; t < 200; ++t) {
      SupervisorInputs in = healthy();
      in.estop_ok = coin(rng);
      in.request_teleop = coin(rng);
      in.request_resume = coin(rng);
      in.request_reset = coin(rng) && coin(rng);
      const S before = sv.state();
      const auto o = sv.step(in, kDt);
      if (before == S::EStopLatched && o.state != S::EStopLatched) {
        REQUIRE(in.request_reset);
        REQUIRE(in.estop_ok);
        REQUIRE(o.state == S::Configured);
        break;
      }
    }
  }
}
