// Faults at the devices, each through the real driver and its mock, and the state the controller ends in.
#include <array>
#include <random>

#include "sim_rig.hpp"

using namespace sim_test;

TEST_CASE("Sim: the controller arms and enters Teleop through the real drivers", "[sim]") {
  Rig r("arm");
  r.to_teleop();
  REQUIRE(r.w->app->gates().drive_enable);
  REQUIRE(r.w->app->gates().blast_valve);
  r.run_ms(200);
  REQUIRE(r.w->app->stats().robot_commands > 100);
  REQUIRE(r.w->board->denso_mock().stats().joint_commands > 0);
}

TEST_CASE("Sim: safety-node heartbeat loss stops (category 1) and latches", "[sim][fault]") {
  Rig r("heartbeat");
  r.to_teleop();
  mocks::ScriptStep step;
  step.at = r.now() + 5 * kMs;
  step.action = mocks::ScriptAction::HeartbeatDropout;
  step.duration = 300 * kMs;
  REQUIRE(r.w->board->safety_node().load_script(std::span<const mocks::ScriptStep>(&step, 1)));
  REQUIRE(r.run_until(SafetyState::Stopping, 60));  // consumer timeout 30 ms + one period
  REQUIRE(r.w->app->gates().reason == SafetyReason::HeartbeatLost);
  REQUIRE_FALSE(r.w->app->gates().blast_valve);
  REQUIRE_FALSE(r.w->app->gates().haptic_force);
  REQUIRE(r.run_until(SafetyState::EStopLatched, 2000));
  REQUIRE_FALSE(r.w->app->gates().drive_enable);
  r.run_ms(500);  // the heartbeat is back: still latched until an explicit reset
  REQUIRE(r.w->app->state() == SafetyState::EStopLatched);
  r.w->app->request(runtime::Request::Reset);
  REQUIRE(r.run_until(SafetyState::Ready, 200));
}

TEST_CASE("Sim: Falcon unplugged in Teleop → Hold, no force, replugged → re-homed and Ready on reset", "[sim][fault]") {
  Rig r("falcon_loss");
  r.to_teleop();
  r.w->board->falcon_mock().unplug();
  REQUIRE(r.run_until(SafetyState::Hold, 5));  // the driver reports loss within 2 ms
  REQUIRE(r.w->app->gates().reason == SafetyReason::HapticLost);
  REQUIRE_FALSE(r.w->app->gates().haptic_force);
  REQUIRE_FALSE(r.w->app->gates().blast_valve);
  r.run_ms(100);
  REQUIRE(r.w->app->state() == SafetyState::Hold);  // nothing resumes by itself
  r.w->board->falcon_mock().replug(r.now());  // a power cycle: the firmware is reloaded, homing again
  r.run_ms(1500);
  REQUIRE(r.w->app->state() == SafetyState::Hold);
  r.w->app->request(runtime::Request::Reset);
  REQUIRE(r.run_until(SafetyState::Homing, 10));
  // The operator homes the grip again: pull it out past the index marks and back.
  for (int t = 0; t < 600; ++t) {
    r.w->board->falcon_mock().set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * t / 600.0)));
    r.run_ms(1);
  }
  REQUIRE(r.run_until(SafetyState::Ready, 200));
}

TEST_CASE("Sim: DENSO silence → Fault (robot link lost), outputs off", "[sim][fault]") {
  Rig r("denso_silence");
  r.to_teleop();
  r.w->board->denso_mock().silence_until(r.now() + 2000 * kMs);
  REQUIRE(r.run_until(SafetyState::Fault, 500));
  REQUIRE(r.w->app->gates().reason == SafetyReason::RobotLinkLost);
  REQUIRE_FALSE(r.w->app->gates().drive_enable);
  REQUIRE_FALSE(r.w->app->gates().send_robot_command);
}

TEST_CASE("Sim: DENSO garbage is counted and does not stop a healthy link", "[sim][fault]") {
  Rig r("denso_garbage");
  r.to_teleop();
  const std::array<std::uint8_t, 12> junk{0xFF, '$', 'Z', 0x00, '*', '1', '\r', 0x80, '$', 'S', ',', '\r'};
  for (int i = 0; i < 5; ++i) {
    r.w->board->denso_mock().send_garbage(junk);
    r.run_ms(40);
  }
  const auto& c = r.w->board->robot().counters();
  REQUIRE(c.garbage_bytes + c.malformed_frames > 0);
  REQUIRE(r.w->app->state() == SafetyState::Teleop);
}

TEST_CASE("Sim: a robot controller error code → Fault, reset only once it is cleared", "[sim][fault]") {
  Rig r("robot_error");
  r.to_teleop();
  r.w->board->denso_mock().inject_controller_error(0x84204051u);  // J1 command speed limit over
  REQUIRE(r.run_until(SafetyState::Fault, 200));
  REQUIRE(r.w->app->gates().reason == SafetyReason::RobotError);
  r.w->app->request(runtime::Request::Reset);
  r.run_ms(50);
  REQUIRE(r.w->app->state() == SafetyState::Fault);
}

TEST_CASE("Sim: e-stop presses at 10,000 random ticks gate every output within the tick they are seen",
          "[sim][fault][estop]") {
  Rig r("estop_random", 5'000);
  r.to_teleop();
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<int> gap(1, 40), hold(1, 15);
  std::bernoulli_distribution coin(0.5);
  std::array<int, 10> pressed_in{};
  std::uint64_t seen = 0, violations = 0;
  mocks::MockSafetyNode& node = r.w->board->safety_node();
  for (int injection = 0; injection < 10'000; ++injection) {
    // Operator actions between presses (reset, then teleop), so presses land in every state.
    const int pause = gap(rng);
    if (coin(rng)) r.w->app->request(runtime::Request::Reset);
    r.run_ms(pause / 2 + 1);
    if (coin(rng)) r.w->app->request(runtime::Request::Teleop);
    r.run_ms(pause - pause / 2);
    pressed_in[static_cast<std::size_t>(r.w->app->state())]++;
    node.press_estop();
    const int h = hold(rng);
    bool was_seen = false;
    for (int t = 0; t < h + 15; ++t) {
      if (t == h) node.release_estop();
      r.run_ms(1);
      if (!was_seen && r.w->board->safety().inputs().estop) was_seen = true;
      if (r.w->board->safety().inputs().estop) {
        const SupervisorOutputs& g = r.w->app->gates();
        const bool gated = !g.blast_valve && !g.haptic_force && !g.motion_from_operator &&
                           (g.state == SafetyState::Stopping || !g.drive_enable);
        if (!gated) ++violations;
      }
    }
    if (was_seen) ++seen;
  }
  INFO("presses seen by the controller: " << seen);
  REQUIRE(violations == 0);
  REQUIRE(seen == 10'000);
  for (SafetyState s : {SafetyState::Ready, SafetyState::Teleop, SafetyState::EStopLatched}) {
    INFO(to_string(s) << ": " << pressed_in[static_cast<std::size_t>(s)]);
    REQUIRE(pressed_in[static_cast<std::size_t>(s)] > 50);
  }
}
