#include "vf2/runtime/teleop_targets.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::runtime {

namespace {
// Below this the two points give no direction (m): the current axis is kept.
constexpr double kMinAxis = 1e-6;

Vec3 axis_or(const Vec3& from_exit_to_spot, const Vec3& fallback) {
  const double n = from_exit_to_spot.norm();
  return n > kMinAxis ? Vec3(from_exit_to_spot / n) : fallback;
}
}  // namespace

const char* to_string(TeleopMode m) {
  switch (m) {
    case TeleopMode::Position: return "position";
    case TeleopMode::Orientation: return "orientation";
    case TeleopMode::StreamLength: return "stream-length";
    case TeleopMode::SixDof: return "six-dof";
  }
  return "unknown";
}

double TeleopTargets::clamp_length(double l) const {
  if (!std::isfinite(l)) return l_s_;
  return std::clamp(l, p_.stream_length_min, p_.stream_length_max);
}

void TeleopTargets::reset(double q7) {
  mode_ = TeleopMode::Position;
  l_s_ = std::isfinite(q7) ? std::clamp(q7, p_.stream_length_min, p_.stream_length_max) : p_.stream_length_min;
}

Targets TeleopTargets::update(const haptic::HapticLoopOutput& h, bool stream_button, const Vec3& n_e) {
  Targets t;
  t.point = h.targets[0];
  const Vec3 n_now = axis_or(n_e, Vec3::UnitX());
  const TeleopMode before = mode_;
  if (h.target_count == 3) {
    // (4.17)–(4.19): p_a1 the tip (the spot), p_a2 = p_a1 − n_a·l_s on the axis, p_a3 off it.
    mode_ = TeleopMode::SixDof;
    t.mode = TargetMode::Full;
    t.direction = axis_or(h.targets[0] - h.targets[1], n_now);
    t.roll_reference = h.targets[2] - h.targets[1];  // made perpendicular to n_t by (3.35)'s roll_target
    t.spot_held = true;  // the tip is the spot: the held slope, no 23 mm dead zone while the nozzle turns
  } else if (h.orientation_mode && stream_button) {
    t.mode = TargetMode::Stream;
    const Vec3 axis = h.targets[0] - h.targets[1];
    if (before != TeleopMode::StreamLength) {
      // The press: the direction is locked, l_s changes from here by the cursor's motion along it.
      locked_direction_ = axis_or(axis, n_now);
      base_length_ = l_s_;
      base_projection_ = axis.dot(locked_direction_);
    }
    mode_ = TeleopMode::StreamLength;
    l_s_ = clamp_length(base_length_ + axis.dot(locked_direction_) - base_projection_);
    t.direction = locked_direction_;
    t.spot_held = true;
  } else if (h.orientation_mode) {
    // (4.8)–(4.10): the locked spot and the direction toward it from the cursor's point.
    mode_ = TeleopMode::Orientation;
    t.mode = TargetMode::Stream;
    t.direction = axis_or(h.targets[0] - h.targets[1], n_now);
    t.spot_held = true;  // the held slope k_s_held: the spot stays within a few mm while the nozzle turns
  } else {
    // (3.30): the spot alone, with J7 held at the operator's l_s in joint space (Targets::hold_stream_length;
    // a second point on the axis instead doubled the pull toward a cursor behind an obstacle beyond what
    // (4.36) sizes K_f for: fig-4-15-kf broke through).
    mode_ = TeleopMode::Position;
    t.mode = TargetMode::Position;
    t.direction = n_now;
    t.hold_stream_length = p_.hold_stream_length;
  }
  t.stream_length = l_s_;
  return t;
}

}  // namespace vf2::runtime
