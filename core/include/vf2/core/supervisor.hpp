#pragma once
// The safety supervisor: one state machine that gates every output of every tick.
//
//   Boot ─config invalid→ Fault;  Boot ─config valid→ Configured ─device present→ Homing ─homed→ Ready ─enable+request→ Teleop | PathFollow
//   Teleop/PathFollow ─dead-man released, pause, stale command, haptic loss→ Hold (category 2: powered, at rest)
//   any ─e-stop, heartbeat loss, overrun budget, stop request→ Stopping (category 1: decelerate to rest, then drop drive
//        enable) → EStopLatched (e-stop / heartbeat) or Fault (overruns)
//   any ─robot error, robot-link loss, invalid configuration→ Fault (drive enable off at once)
//   EStopLatched ─e-stop released AND reset→ Configured … ; Fault ─cause cleared AND reset→ Configured …
// Nothing restarts motion by itself: Teleop and PathFollow are entered only on a request with the
// enable held, and every way out of Hold, EStopLatched and Fault needs an explicit request.
#include <cstdint>

namespace vf2 {

enum class SafetyState : std::uint8_t {
  Boot,
  Configured,
  Homing,
  Ready,
  Teleop,
  PathFollow,
  Hold,
  Stopping,
  EStopLatched,
  Fault,
};
[[nodiscard]] const char* to_string(SafetyState s);

// Why the last transition happened (for the status line, telemetry and logs).
enum class SafetyReason : std::uint8_t {
  None,
  ConfigValid,
  ConfigInvalid,
  DevicePresent,
  Homed,
  OperatorRequest,
  EnableReleased,
  PauseRequest,
  StaleCommand,
  HapticLost,
  EStop,
  HeartbeatLost,
  OverrunBudget,
  RobotError,
  RobotLinkLost,
  AtRest,
  StopTimeout,
  Reset,
  StopRequest,
  RestrictedSurface,  // the blast-valve interlock holds the valve shut (blast_interlock.hpp); no state change
};
[[nodiscard]] const char* to_string(SafetyReason r);

struct SupervisorInputs {
  bool config_valid = false;
  bool estop_ok = false;           // e-stop chain healthy (a stale PDO, bus-off or error frame reads false)
  bool heartbeat_ok = false;       // safety node heartbeat within its timeout
  bool haptic_ok = false;          // haptic device present and healthy
  bool haptic_homed = false;
  bool robot_link_ok = false;      // robot link healthy (replies in time in closed loop)
  std::uint32_t robot_error = 0;   // robot controller error code, 0 = none
  bool overrun_budget_exceeded = false;
  bool command_stale = false;      // the motion source (cursor / path) stopped updating
  bool enable_held = false;        // the dead-man grip button
  bool robot_at_rest = false;      // virtual robot and arm at rest (Stopping → drive off)
  // Operator requests (edges; each acts in the tick it is set).
  bool request_teleop = false;
  bool request_path = false;
  bool request_pause = false;
  bool request_resume = false;
  bool request_reset = false;
  bool request_stop = false;   // an orderly category 1 stop (SIGTERM, the operator's stop button)
};

// What this tick may do. Every field defaults to the safe value.
struct SupervisorOutputs {
  SafetyState state = SafetyState::Boot;
  bool motion_from_operator = false;  // cursor / path targets drive the virtual robot
  bool decelerate = false;            // brake the virtual robot to rest (Stopping)
  bool send_robot_command = false;    // joint commands go to the arm (motion or deceleration)
  bool robot_hold = false;            // the arm is told to hold position
  bool haptic_force = false;          // force to the operator (zero on any fault)
  bool blast_valve = false;           // only in Teleop/PathFollow with the enable held
  bool drive_enable = false;          // drive power (off in EStopLatched, Fault, Boot)
  SafetyReason reason = SafetyReason::None;
  // The blast-valve interlock (a gate after this state machine, blast_interlock.hpp) held back a valve
  // this state allowed: blast_valve is then false and valve_reason RestrictedSurface.
  bool valve_interlocked = false;
  SafetyReason valve_reason = SafetyReason::None;
};

struct SupervisorConfig {
  double stop_timeout_s = 1.0;  // Stopping: drop drive enable after this even if not at rest
};

class Supervisor {
 public:
  explicit Supervisor(SupervisorConfig cfg = {}) : cfg_(cfg) {}

  // One tick: applies the transitions for these inputs, then returns the gated outputs of the new
  // state, so an e-stop seen in this tick gates this tick's outputs.
  [[nodiscard]] SupervisorOutputs step(const SupervisorInputs& in, double dt);

  [[nodiscard]] SafetyState state() const { return state_; }
  [[nodiscard]] SafetyReason reason() const { return reason_; }
  [[nodiscard]] std::uint64_t transitions() const { return transitions_; }

 private:
  void go(SafetyState s, SafetyReason r);
  [[nodiscard]] SupervisorOutputs outputs(const SupervisorInputs& in) const;

  SupervisorConfig cfg_;
  SafetyState state_ = SafetyState::Boot;
  SafetyReason reason_ = SafetyReason::None;
  SafetyState stop_target_ = SafetyState::EStopLatched;
  SafetyState resume_to_ = SafetyState::Teleop;  // the mode Hold returns to on an explicit resume
  double stopping_for_s_ = 0.0;
  bool needs_rehome_ = false;
  std::uint64_t transitions_ = 0;
};

}  // namespace vf2
