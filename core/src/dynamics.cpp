#include "vf2/core/dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace vf2 {

void VirtualRobot::configure(const RobotModel& m) {
  for (int j = 0; j < kJoints; ++j) {
    const JointSpec& s = m.joints[static_cast<std::size_t>(j)];
    inertia_[j] = s.inertia;
    damping_[j] = s.damping;
    stiffness_[j] = s.stiffness;
    lo_[j] = s.min;
    hi_[j] = s.max;
    vmax_[j] = s.max_speed;
  }
  state_.q = state_.q.cwiseMax(lo_).cwiseMin(hi_);
  state_.qd.setZero();
}

Status VirtualRobot::reset(const JointVec& q) {
  if (!q.allFinite()) return Status::NonFiniteInput;
  state_.q = q.cwiseMax(lo_).cwiseMin(hi_);
  state_.qd.setZero();
  return Status::Ok;
}

Status VirtualRobot::reseat(const JointVec& q_measured, bool zero_velocity) {
  if (!q_measured.allFinite()) return Status::NonFiniteInput;
  state_.q = q_measured.cwiseMax(lo_).cwiseMin(hi_);
  if (zero_velocity) state_.qd.setZero();
  return Status::Ok;
}

Status VirtualRobot::set_speed_override(double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0)) return Status::InvalidArgument;
  override_ = fraction;
  return Status::Ok;
}

Status VirtualRobot::step(const JointVec& torque, double dt) {
  if (!torque.allFinite() || !std::isfinite(dt)) return Status::NonFiniteInput;
  if (!(dt > 0.0)) return Status::InvalidArgument;
  limits_ = {};
  JointState next = state_;
  for (int j = 0; j < kJoints; ++j) {
    const double I = inertia_[j], b = damping_[j], k = stiffness_[j];
    // Backward Euler (see dynamics.hpp).
    double v = (torque[j] - k * state_.q[j] + I * state_.qd[j] / dt) / (I / dt + b + k * dt);
    const double vlim = vmax_[j] * override_;
    if (std::abs(v) > vlim) {
      v = std::copysign(vlim, v);
      limits_.speed = static_cast<std::uint8_t>(limits_.speed | (1u << j));
    }
    double q = state_.q[j] + dt * v;
    if (q >= hi_[j]) {
      q = hi_[j];
      if (v > 0.0) v = 0.0;  // no motion into the limit
      limits_.position = static_cast<std::uint8_t>(limits_.position | (1u << j));
    } else if (q <= lo_[j]) {
      q = lo_[j];
      if (v < 0.0) v = 0.0;
      limits_.position = static_cast<std::uint8_t>(limits_.position | (1u << j));
    }
    next.q[j] = q;
    next.qd[j] = v;
  }
  if (!next.q.allFinite() || !next.qd.allFinite()) return Status::NonFiniteState;
  state_ = next;
  return Status::Ok;
}

}  // namespace vf2
