#include "vf2/core/supervisor.hpp"
#include "vf2/core/mutation.hpp"

namespace vf2 {

const char* to_string(SafetyState s) {
  switch (s) {
    case SafetyState::Boot: return "Boot";
    case SafetyState::Configured: return "Configured";
    case SafetyState::Homing: return "Homing";
    case SafetyState::Ready: return "Ready";
    case SafetyState::Teleop: return "Teleop";
    case SafetyState::PathFollow: return "PathFollow";
    case SafetyState::Hold: return "Hold";
    case SafetyState::Stopping: return "Stopping";
    case SafetyState::EStopLatched: return "EStopLatched";
    case SafetyState::Fault: return "Fault";
  }
  return "?";
}

const char* to_string(SafetyReason r) {
  switch (r) {
    case SafetyReason::None: return "none";
    case SafetyReason::ConfigValid: return "configuration valid";
    case SafetyReason::ConfigInvalid: return "configuration invalid";
    case SafetyReason::DevicePresent: return "haptic device present";
    case SafetyReason::Homed: return "haptic device homed";
    case SafetyReason::OperatorRequest: return "operator request";
    case SafetyReason::EnableReleased: return "enable (dead-man) released";
    case SafetyReason::PauseRequest: return "pause requested";
    case SafetyReason::StaleCommand: return "stale command";
    case SafetyReason::HapticLost: return "haptic device lost";
    case SafetyReason::EStop: return "e-stop";
    case SafetyReason::HeartbeatLost: return "safety-node heartbeat lost";
    case SafetyReason::OverrunBudget: return "deadline overruns beyond budget";
    case SafetyReason::RobotError: return "robot controller error";
    case SafetyReason::RobotLinkLost: return "robot link lost";
    case SafetyReason::AtRest: return "at rest";
    case SafetyReason::StopTimeout: return "stop timeout";
    case SafetyReason::Reset: return "reset";
    case SafetyReason::StopRequest: return "stop requested";
    case SafetyReason::RestrictedSurface: return "blast stream near a restricted surface";
  }
  return "?";
}

void Supervisor::go(SafetyState s, SafetyReason r) {
  if (s == state_) return;
  if (s == SafetyState::Stopping) stopping_for_s_ = 0.0;
  state_ = s;
  reason_ = r;
  ++transitions_;
}

namespace {
bool robot_in_use(SafetyState s) {
  return s == SafetyState::Ready || s == SafetyState::Teleop || s == SafetyState::PathFollow ||
         s == SafetyState::Hold || s == SafetyState::Stopping;
}
bool moving_or_powered(SafetyState s) {
  return s == SafetyState::Ready || s == SafetyState::Teleop || s == SafetyState::PathFollow ||
         s == SafetyState::Hold;
}
}  // namespace

SupervisorOutputs Supervisor::step(const SupervisorInputs& in, double dt) {
  const SafetyState s = state_;
  const bool latched = s == SafetyState::EStopLatched || s == SafetyState::Fault;

  // 1. Conditions that override every state (highest priority first).
  if (s != SafetyState::Boot && s != SafetyState::Fault && !in.config_valid) {
    go(SafetyState::Fault, SafetyReason::ConfigInvalid);
  } else if (s != SafetyState::Boot && s != SafetyState::Fault && in.robot_error != 0 && !VF2_MUTANT(8)) {
    go(SafetyState::Fault, SafetyReason::RobotError);
  } else if (robot_in_use(s) && !in.robot_link_ok && !VF2_MUTANT(9)) {
    go(SafetyState::Fault, SafetyReason::RobotLinkLost);
  } else if (s != SafetyState::Boot && !latched && s != SafetyState::Stopping &&
             (!in.estop_ok || (!in.heartbeat_ok && !VF2_MUTANT(10)))) {
    // A lost heartbeat also reads as e-stop on the safety I/O: name the root cause.
    const SafetyReason why = in.heartbeat_ok ? SafetyReason::EStop : SafetyReason::HeartbeatLost;
    stop_target_ = SafetyState::EStopLatched;
    go(moving_or_powered(s) ? SafetyState::Stopping : SafetyState::EStopLatched, why);
  } else if (s != SafetyState::Boot && !latched && s != SafetyState::Stopping && in.request_stop) {
    stop_target_ = SafetyState::EStopLatched;
    go(moving_or_powered(s) ? SafetyState::Stopping : SafetyState::EStopLatched, SafetyReason::StopRequest);
  } else if (s != SafetyState::Boot && !latched && s != SafetyState::Stopping && in.overrun_budget_exceeded && !VF2_MUTANT(11)) {
    stop_target_ = SafetyState::Fault;
    go(moving_or_powered(s) ? SafetyState::Stopping : SafetyState::Fault, SafetyReason::OverrunBudget);
  } else {
    // 2. The state's own transitions.
    switch (s) {
      case SafetyState::Boot:
        // An invalid configuration is a Fault with its reason, not a silent Boot: the status line,
        // telemetry and summary then say why nothing arms.
        if (in.config_valid) go(SafetyState::Configured, SafetyReason::ConfigValid);
        else go(SafetyState::Fault, SafetyReason::ConfigInvalid);
        break;
      case SafetyState::Configured:
        if (in.haptic_ok) go(SafetyState::Homing, SafetyReason::DevicePresent);
        break;
      case SafetyState::Homing:
        if (!in.haptic_ok) {
          go(SafetyState::Configured, SafetyReason::HapticLost);
        } else if (in.haptic_homed && in.robot_link_ok) {
          needs_rehome_ = false;
          go(SafetyState::Ready, SafetyReason::Homed);
        }
        break;
      case SafetyState::Ready:
        if (!in.haptic_ok) {
          go(SafetyState::Configured, SafetyReason::HapticLost);
        } else if (in.enable_held && !in.command_stale && in.request_teleop && in.haptic_homed) {
          go(SafetyState::Teleop, SafetyReason::OperatorRequest);
        } else if (in.enable_held && !in.command_stale && in.request_path) {
          go(SafetyState::PathFollow, SafetyReason::OperatorRequest);
        }
        break;
      case SafetyState::Teleop:
      case SafetyState::PathFollow:
        if (!in.haptic_ok && !VF2_MUTANT(13)) {
          needs_rehome_ = true;
          resume_to_ = s;
          go(SafetyState::Hold, SafetyReason::HapticLost);
        } else if (!in.enable_held && !VF2_MUTANT(14)) {
          resume_to_ = s;
          go(SafetyState::Hold, SafetyReason::EnableReleased);
        } else if (in.request_pause) {
          resume_to_ = s;
          go(SafetyState::Hold, SafetyReason::PauseRequest);
        } else if (in.command_stale) {
          resume_to_ = s;
          go(SafetyState::Hold, SafetyReason::StaleCommand);
        }
        break;
      case SafetyState::Hold:
        if (in.request_reset && in.haptic_ok) {
          go(needs_rehome_ ? SafetyState::Homing : SafetyState::Ready, SafetyReason::Reset);
        } else if (in.request_resume && in.enable_held && !in.command_stale && in.haptic_ok && !needs_rehome_) {
          go(resume_to_, SafetyReason::OperatorRequest);
        }
        break;
      case SafetyState::Stopping:
        stopping_for_s_ += dt;
        if (in.robot_at_rest && !VF2_MUTANT(7)) {
          go(VF2_MUTANT(3) ? SafetyState::Ready : stop_target_, SafetyReason::AtRest);
        } else if (stopping_for_s_ >= cfg_.stop_timeout_s * (VF2_MUTANT(7) ? 2.0 : 1.0)) {
          go(VF2_MUTANT(3) ? SafetyState::Ready : stop_target_, SafetyReason::StopTimeout);
        }
        break;
      case SafetyState::EStopLatched:
        if (in.request_reset && (in.estop_ok || VF2_MUTANT(1)) && in.heartbeat_ok && in.config_valid) {
          needs_rehome_ = true;
          go(SafetyState::Configured, SafetyReason::Reset);
        }
        break;
      case SafetyState::Fault:
        if (in.request_reset && in.config_valid && (in.robot_error == 0 || VF2_MUTANT(12)) &&
            (in.robot_link_ok || VF2_MUTANT(17)) &&
            !in.overrun_budget_exceeded && in.estop_ok && in.heartbeat_ok) {
          needs_rehome_ = true;
          go(SafetyState::Configured, SafetyReason::Reset);
        }
        break;
    }
  }
  return outputs(in);
}

SupervisorOutputs Supervisor::outputs(const SupervisorInputs& in) const {
  SupervisorOutputs o;
  o.state = state_;
  o.reason = reason_;
  switch (state_) {
    case SafetyState::Ready:
    case SafetyState::Hold:
      o.drive_enable = true;
      o.robot_hold = true;
      if (state_ == SafetyState::Hold && VF2_MUTANT(4)) o.blast_valve = true;
      if (state_ == SafetyState::Hold && VF2_MUTANT(19)) o.haptic_force = true;
      break;
    case SafetyState::Teleop:
    case SafetyState::PathFollow:
      o.drive_enable = true;
      o.motion_from_operator = true;
      o.send_robot_command = true;
      o.haptic_force = true;
      o.blast_valve = in.enable_held;
      break;
    case SafetyState::Stopping:
      o.drive_enable = true;
      o.decelerate = true;
      o.send_robot_command = true;
      o.haptic_force = VF2_MUTANT(5);
      o.blast_valve = VF2_MUTANT(6) && in.enable_held;
      o.motion_from_operator = VF2_MUTANT(18);
      break;
    case SafetyState::Boot:
    case SafetyState::Configured:
    case SafetyState::Homing:
    case SafetyState::EStopLatched:
    case SafetyState::Fault:
      o.drive_enable = (state_ == SafetyState::EStopLatched && VF2_MUTANT(2)) || (state_ == SafetyState::Fault && VF2_MUTANT(15));
      o.send_robot_command = state_ == SafetyState::Fault && VF2_MUTANT(16);
      break;
  }
  return o;
}

}  // namespace vf2
