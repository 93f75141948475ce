#pragma once
// The virtual robot of the Force Control algorithm: Γ = I q̈ + β q̇ + κ q (3.7) with diagonal I, β, κ,
// integrated at a fixed step, with joint position and speed limits.
//
// Integrator: backward (implicit) Euler on the linear joint model,
//   I (q̇' − q̇)/dt + β q̇' + κ q' = Γ,   q' = q + dt q̇'
//   ⇒ q̇' = (Γ − κ q + I q̇ / dt) / (I/dt + β + κ dt).
// Chosen because it is unconditionally stable and dissipative for every I > 0, β ≥ 0, κ ≥ 0 and dt:
// the stiff repulsive fields of the later issues (large effective κ from steep force gradients) at
// 1 kHz cannot make it diverge, whereas explicit or semi-implicit Euler would need dt < 2/ω_n. Its
// fixed point under constant Γ is exactly q = κ⁻¹Γ, and with Γ = κ = 0 the speed decays
// monotonically (I/(I + β dt) < 1 per step), so the kinetic energy never increases.
#include "vf2/core/robot_model.hpp"

namespace vf2 {

struct JointState {
  JointVec q = JointVec::Zero();
  JointVec qd = JointVec::Zero();
};

// Which limits acted in the last step (bit j = joint j).
struct LimitFlags {
  std::uint8_t position = 0;
  std::uint8_t speed = 0;
};

class VirtualRobot {
 public:
  VirtualRobot() = default;
  explicit VirtualRobot(const RobotModel& m) { configure(m); }

  void configure(const RobotModel& m);

  // Places the virtual robot at q (clamped into the joint limits) at rest. Refuses non-finite q.
  [[nodiscard]] Status reset(const JointVec& q);
  // Re-seats the virtual robot on measured joints (closed-loop mode, §4.5.3.2), keeping q̇ unless
  // told otherwise. Refuses non-finite input.
  [[nodiscard]] Status reseat(const JointVec& q_measured, bool zero_velocity);

  // One step of dt seconds under joint torque-force Γ. A non-finite Γ or dt ≤ 0 is refused
  // (NonFiniteInput / InvalidArgument) and the state is held; a non-finite result is refused
  // (NonFiniteState) and the state is held.
  [[nodiscard]] Status step(const JointVec& torque, double dt);

  // Speed override fraction in (0, 1]: joint speed limits are max_speed × override (the thesis ran
  // the robot at 25 % and 50 %).
  [[nodiscard]] Status set_speed_override(double fraction);
  [[nodiscard]] double speed_override() const { return override_; }

  [[nodiscard]] const JointState& state() const { return state_; }
  [[nodiscard]] LimitFlags last_limits() const { return limits_; }
  [[nodiscard]] const JointVec& lower() const { return lo_; }
  [[nodiscard]] const JointVec& upper() const { return hi_; }
  [[nodiscard]] const JointVec& max_speed() const { return vmax_; }

 private:
  JointState state_{};
  JointVec inertia_ = JointVec::Ones();
  JointVec damping_ = JointVec::Zero();
  JointVec stiffness_ = JointVec::Zero();
  JointVec lo_ = JointVec::Constant(-1e9);
  JointVec hi_ = JointVec::Constant(1e9);
  JointVec vmax_ = JointVec::Constant(1e9);
  double override_ = 1.0;
  LimitFlags limits_{};
};

}  // namespace vf2
