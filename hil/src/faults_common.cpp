#include "vf2/hil/faults_common.hpp"

#include <sstream>

#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil::faults {

using namespace vf2;

const std::vector<MapPoint>& bridge_cloud(std::size_t points) {
  static std::map<std::size_t, std::vector<MapPoint>> cache;
  auto it = cache.find(points);
  if (it == cache.end()) it = cache.emplace(points, scene::default_bridge_cloud(points, 3)).first;
  return it->second;
}

Sim::Sim(const std::string& out_dir, std::uint64_t seed, std::size_t points, const runtime::AppParams& params) {
  opt.out_dir = out_dir;
  opt.seed = seed;
  opt.live_status = false;
  w = std::make_unique<hil::SimWorld>(opt, bridge_cloud(points), params);
}

void Sim::tick() {
  w->step_once();  // also feeds the runner's overrun count …
  // … to which injected overruns are added (a simulated deadline overrun burst).
  w->app->set_overruns(w->runner().stats().counters.overruns + extra_overruns);
  if (w->app->stats().ticks % 1024 == 0) (void)w->telemetry->drain();  // lockstep: nothing dropped
}

bool Sim::to_teleop(const std::function<void()>& per_tick) {
  // The homing pass (grip pulled out past the index marks and back), as tests/boards_sim/sim_rig.hpp.
  for (int t = 0; t < 700; ++t) {
    const double z = 0.04 * std::sin(kPi * std::min(t, 600) / 600.0);
    (void)w->board->falcon_mock().set_grip_position(Vec3(0, 0, z));
    w->board->falcon_mock().set_buttons(enable ? 0x1 : 0x0);
    tick();
    per_tick();
  }
  w->app->request(runtime::Request::Reset);
  for (int t = 0; t < 1000 && state() != SafetyState::Ready; ++t) {
    tick();
    per_tick();
  }
  if (state() != SafetyState::Ready) return false;
  w->app->request(runtime::Request::Teleop);
  for (int t = 0; t < 100 && state() != SafetyState::Teleop; ++t) {
    tick();
    per_tick();
  }
  return state() == SafetyState::Teleop;
}

bool gated(Gate g, const SupervisorOutputs& o) {
  switch (g) {
    case Gate::None: return true;
    // Category 1: no blast, no force, no operator motion; drive power only while decelerating.
    case Gate::Stop: return !o.blast_valve && !o.haptic_force && !o.motion_from_operator &&
                            (o.state == SafetyState::Stopping || !o.drive_enable);
    // Fault: everything off at once.
    case Gate::Fault: return !o.drive_enable && !o.send_robot_command && !o.blast_valve && !o.haptic_force;
    // Hold (category 2): no blast, no force, no operator motion.
    case Gate::Hold: return !o.blast_valve && !o.haptic_force && !o.motion_from_operator;
  }
  return false;
}

const char* to_string(Gate g) {
  switch (g) {
    case Gate::None: return "none";
    case Gate::Stop: return "stop";
    case Gate::Fault: return "fault";
    case Gate::Hold: return "hold";
  }
  return "?";
}

InvariantChecker::InvariantChecker(Sim& s) : s_(s), prev_(s.state()) {}

void InvariantChecker::fail(const std::string& what) {
  if (violations.size() < 20) violations.push_back("tick " + std::to_string(s_.ticks()) + ": " + what);
  else if (violations.size() == 20) violations.push_back("… (further violations of this run not listed)");
}

void InvariantChecker::check(bool reset_requested, bool resume_requested) {
  const runtime::ControlApp& app = *s_.w->app;
  const SupervisorOutputs& g = app.gates();
  const SafetyState cur = g.state;

  // 1. No recovery without the explicit request: out of EStopLatched / Fault / Stopping only on a reset,
  //    out of Hold into motion only on teleop / resume / path.
  const bool latched = prev_ == SafetyState::EStopLatched || prev_ == SafetyState::Fault;
  if (latched && cur != SafetyState::EStopLatched && cur != SafetyState::Fault && !reset_requested)
    fail(std::string("left ") + vf2::to_string(prev_) + " for " + vf2::to_string(cur) + " without a reset");
  if (prev_ == SafetyState::Stopping && cur != SafetyState::Stopping && cur != SafetyState::EStopLatched &&
      cur != SafetyState::Fault && !reset_requested)
    fail(std::string("left Stopping for ") + vf2::to_string(cur) + " without a reset");
  if (prev_ == SafetyState::Hold && (cur == SafetyState::Teleop || cur == SafetyState::PathFollow) && !resume_requested)
    fail(std::string("Hold → ") + vf2::to_string(cur) + " without a request");

  // 2. Joint commands inside the joint range and the speed limits (rate between consecutive commands).
  const VirtualRobot& robot = app.controller().robot();
  if (g.send_robot_command) {
    const hal::ArmJoints cmd = app.last_command();
    ++commands_checked;
    for (std::size_t j = 0; j < hal::kArmJoints; ++j) {
      const int ji = static_cast<int>(j);
      if (!std::isfinite(cmd[j]) || cmd[j] < robot.lower()[ji] - 1e-9 || cmd[j] > robot.upper()[ji] + 1e-9) {
        std::ostringstream m;
        m << "J" << j + 1 << " command " << cmd[j] << " rad outside [" << robot.lower()[ji] << ", " << robot.upper()[ji] << "]";
        fail(m.str());
      }
      if (prev_sent_) {
        const double dt = s_.w->params.dt;
        const double speed = std::fabs(cmd[j] - prev_cmd_[j]) / dt;
        const double limit = robot.max_speed()[ji] * robot.speed_override();
        if (speed > limit * (1.0 + 1e-6) + 1e-9) {
          std::ostringstream m;
          m << "J" << j + 1 << " commanded at " << speed << " rad/s > limit " << limit;
          fail(m.str());
        }
      }
    }
    prev_cmd_ = cmd;
  }
  prev_sent_ = g.send_robot_command;

  // 3. No obstacle point inside any D_min (the controller's capsule clearances; negative = intrusion).
  const runtime::RunStats& st = app.stats();
  if (st.intrusion_ticks != prev_intrusions_) fail("an obstacle point inside D_min");
  // Self and platform (issue 16): measured and reported (cmd_faults' report), NOT yet a violation — the first
  // runs found real self intrusions (seed 265: a configured pair 2.8 mm inside D_min in Teleop) that belong to
  // the field's owner; RELIABILITY.md, "Fault campaign", says so. Only ticks in which the controller stepped.
  if (const StepOutput& so = app.step_output(); g.send_robot_command && so.map_present) {
    if (std::isfinite(so.min_self_clearance)) {
      min_self_clearance = std::fmin(min_self_clearance, so.min_self_clearance);
      if (so.min_self_clearance < 0.0) ++self_intrusion_ticks;
    }
    if (std::isfinite(so.min_platform_clearance)) {
      min_platform_clearance = std::fmin(min_platform_clearance, so.min_platform_clearance);
      if (so.min_platform_clearance < 0.0) ++platform_intrusion_ticks;
    }
  }
  prev_intrusions_ = st.intrusion_ticks;
  const StepOutput& o = app.step_output();
  for (int c = 0; c < app.controller().config().capsules.count; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (o.obstacle_found[i]) min_clearance = std::fmin(min_clearance, o.clearance[i]);
  }

  // 3b. No sustained oscillation in a field (boards/oscillation.hpp): reported once, when it first fires.
  const bool was = oscillation.oscillating();
  oscillation.step(s_.ticks(), o.qd, o.force_count > 0 && g.send_robot_command);
  if (!was && oscillation.oscillating()) {
    if (oscillation_is_violation) fail(vf2::hil::oscillation_text(oscillation));
    else findings.push_back("tick " + std::to_string(s_.ticks()) + ": " + vf2::hil::oscillation_text(oscillation));
  }

  // 4. The haptic force: finite and inside the device's per-axis capacity; zero at the device once gated off.
  const Vec3 cap = s_.w->params.haptic.limits.capacity_N;
  if (g.haptic_force) {
    const Vec3 f = app.haptic_output().wrench.force;
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(f[a]) || std::fabs(f[a]) > cap[a] + 1e-9) {
        std::ostringstream m;
        m << "haptic force axis " << a << " = " << f[a] << " N outside ±" << cap[a] << " N";
        fail(m.str());
      }
    force_off_ticks_ = 0;
  } else {
    ++force_off_ticks_;
  }
  const Vec3 felt = s_.w->board->falcon_mock().cartesian_force();
  if (!felt.allFinite()) fail("non-finite force at the Falcon's grip");
  // Two ticks for the zero command to cross the USB link and be applied by the firmware.
  if (force_off_ticks_ > 3 && s_.w->board->falcon_mock().phase() == mocks::MockFalcon::Phase::Running &&
      felt.norm() > 1e-6) {
    std::ostringstream m;
    m << "force gated off for " << force_off_ticks_ << " ticks but " << felt.norm() << " N at the grip";
    fail(m.str());
  }
  // 5. Restricted surfaces (issue 20): never a tick with the blast valve enabled on its wire (the RPDO bit
  //    the safety node last received) and the arm's stream (as the mock robot reports it) within the
  //    restricted clearance. Only when the world has restricted points (SimWorld::load_restricted).
  if (!s_.w->restricted_cloud.empty()) {
    const mocks::WireSignal& valve = s_.w->board->safety_node().wire_blast_valve();
    if (valve.seen() && valve.level()) {
      const double d = measured_stream_restricted_distance(*s_.w);
      min_restricted_valve_open = std::min(min_restricted_valve_open, d);
      if (d < s_.w->params.interlock.clearance) {
        std::ostringstream m;
        m << "blast valve enabled on the wire with the stream " << d * 1e3 << " mm from a restricted point (clearance "
          << s_.w->params.interlock.clearance * 1e3 << " mm)";
        fail(m.str());
      }
    }
  }
  prev_ = cur;
}

}  // namespace vf2::hil::faults
