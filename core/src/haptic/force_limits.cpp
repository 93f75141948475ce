#include "vf2/core/haptic/force_limits.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::haptic {

Vec3 soft_limit(const Vec3& f, const Vec3& capacity, double knee) {
  double r = 0.0;  // the largest per-axis load ratio
  for (int i = 0; i < 3; ++i) r = std::max(r, std::abs(f[i]) / capacity[i]);
  if (!(r > knee)) return f;
  const double span = 1.0 - knee;
  // tanh saturates to exactly 1.0 in floating point for large arguments; (1 − 1e-9) keeps g < 1.
  const double g = knee + span * (1.0 - 1e-9) * std::tanh((r - knee) / span);
  Vec3 out = f * (g / r);
  // Rounding guard only: the scaling above already puts every axis below g·cap < cap.
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(out[i], -capacity[i], capacity[i]);
  return out;
}

void ForceLimiter::reset() {
  last_force_.setZero();
  last_position_.setZero();
  have_position_ = false;
  seat_next_ = false;
}

void ForceLimiter::reseat() {
  last_force_.setZero();
  if (have_position_) seat_next_ = true;
}

ForceFault ForceLimiter::check_sample(const Vec3& device_position, double dt) {
  if (!device_position.allFinite() || !std::isfinite(dt) || !(dt > 0.0)) {
    // Zero now; the position reference is dropped so the next good sample re-seats it.
    reset();
    return ForceFault::NonFiniteInput;
  }
  if (!have_position_) {
    // First sample (or first after a fault): nothing to compare against yet, render nothing.
    last_position_ = device_position;
    have_position_ = true;
    last_force_.setZero();
    return ForceFault::Recovering;
  }
  if (seat_next_) {
    // After reseat(): the grip may have moved while nobody watched; this sample is the new reference.
    last_position_ = device_position;
    seat_next_ = false;
    return ForceFault::None;
  }
  const double step = (device_position - last_position_).norm();
  last_position_ = device_position;
  if (step > p_.max_device_speed_m_per_s * dt + p_.jump_allowance_m) {
    last_force_.setZero();
    return ForceFault::PositionJump;
  }
  return ForceFault::None;
}

LimitedForce ForceLimiter::limit(const Vec3& requested, double dt) {
  LimitedForce out;
  if (!requested.allFinite() || !std::isfinite(dt) || !(dt > 0.0)) {
    out.fault = ForceFault::NonFiniteInput;
    last_force_.setZero();
    return out;
  }
  const Vec3 limited = soft_limit(requested, p_.capacity_N, p_.soft_knee);
  out.soft_limited = (limited != requested);

  // Rate limit. Both ends of the step lie inside the capacity box, which is convex, so every point of
  // the step does too: the rate limit can never push an axis past its capacity.
  Vec3 delta = limited - last_force_;
  const double max_step = p_.max_rate_N_per_s * dt;
  const double delta_norm = delta.norm();
  if (delta_norm > max_step) {
    delta *= max_step / delta_norm;
    out.rate_limited = true;
  }
  Vec3 f = last_force_ + delta;
  for (int i = 0; i < 3; ++i) f[i] = std::clamp(f[i], -p_.capacity_N[i], p_.capacity_N[i]);
  last_force_ = f;
  out.force = f;
  return out;
}

LimitedForce ForceLimiter::apply(const Vec3& requested, const Vec3& device_position, double dt) {
  const ForceFault fault = check_sample(device_position, dt);
  if (fault != ForceFault::None) {
    LimitedForce out;
    out.fault = fault;
    return out;
  }
  if (!requested.allFinite()) {
    // A non-finite request also drops the position reference: whatever produced it is suspect.
    reset();
    LimitedForce out;
    out.fault = ForceFault::NonFiniteInput;
    return out;
  }
  return limit(requested, dt);
}

PassivityCheck check_passivity(double hand_stiffness_N_per_m, double device_damping_Ns_per_m, double period_s) {
  PassivityCheck c;
  c.stiffness_N_per_m = hand_stiffness_N_per_m;
  c.required_damping_Ns_per_m = hand_stiffness_N_per_m * period_s / 2.0;
  c.max_stiffness_N_per_m = period_s > 0.0 ? 2.0 * device_damping_Ns_per_m / period_s : 0.0;
  c.passive = device_damping_Ns_per_m > c.required_damping_Ns_per_m;
  return c;
}

}  // namespace vf2::haptic
