#include "vf2/core/haptic/workspace.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::haptic {

Mat3 camera_rotation(double yaw, double pitch, double roll) {
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cr = std::cos(roll), sr = std::sin(roll);
  Mat3 rz, rx, ry;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  rx << 1, 0, 0, 0, cp, -sp, 0, sp, cp;
  ry << cr, 0, sr, 0, 1, 0, -sr, 0, cr;
  return rz * rx * ry;  // (4.22)
}

void WorkspaceMapper::configure(const WorkspaceParams& p) {
  p_ = p;
  R_ = camera_rotation(p.yaw_rad, p.pitch_rad, p.roll_rad);
  reset();
}

void WorkspaceMapper::reset() {
  s_ = WorkspaceState{};
  k_original_ = std::clamp(p_.k_sc_initial, p_.k_sc_min, p_.k_sc_max);
  s_.k_sc = k_original_;
  s_.origin_world = p_.initial_origin_m;
  s_.cursor_world = s_.origin_world;
  last_h_p_a_.setZero();
  have_sample_ = false;
  place_pending_ = false;
}

void WorkspaceMapper::place_cursor(const Vec3& cursor_world) {
  // The state shows the placement at once (with the last grip known); the next update() seats the
  // origin on THAT tick's grip, so a grip that moved while the mapper was not updated (outside Teleop)
  // cannot make the cursor jump, and the speed filter restarts there (no difference-quotient spike).
  s_.origin_world = cursor_world - s_.k_sc * (R_ * last_h_p_a_);
  s_.cursor_world = cursor_world;
  place_pending_ = true;
  placed_cursor_ = cursor_world;
}

Status WorkspaceMapper::update(const Vec3& h_p_a, const Vec3& h_n_a, double dt) {
  if (!h_p_a.allFinite() || !h_n_a.allFinite() || !std::isfinite(dt) || !(dt > 0.0))
    return Status::NonFiniteInput;
  const WorkspaceState before = s_;
  const Vec3 before_sample = last_h_p_a_;
  const bool before_have = have_sample_;

  if (!have_sample_ || place_pending_) {
    // First sample, or the first after a re-seat: no speed yet (the filter restarts at rest); the
    // cursor is placed by (4.25) with the current origin, or on the placed point for this grip.
    last_h_p_a_ = h_p_a;
    have_sample_ = true;
    s_.hand_velocity.setZero();
    if (place_pending_) s_.origin_world = placed_cursor_ - s_.k_sc * (R_ * h_p_a);
    place_pending_ = false;
  } else {
    // Difference quotient through a first-order low-pass (see the header for cut-off and delay).
    Vec3 raw = (h_p_a - last_h_p_a_) / dt;
    // Bounded: a step faster than the grip can move is integrated as the physical limit (see header).
    const double raw_speed = raw.norm();
    const double v_max = p_.max_hand_speed_m_per_s;
    if (std::isfinite(v_max) && v_max > 0.0 && raw_speed > v_max) raw *= v_max / raw_speed;
    const double alpha = 1.0 - std::exp(-2.0 * kPi * p_.filter_cutoff_hz * dt);
    s_.hand_velocity += alpha * (raw - s_.hand_velocity);
    last_h_p_a_ = h_p_a;
  }

  const double speed = s_.hand_velocity.norm();
  // Hysteresis around v_ht: switch up above v_ht + band, down below v_ht − band.
  if (s_.fast) {
    if (speed < p_.v_ht_m_per_s - p_.v_hysteresis_m_per_s) s_.fast = false;
  } else {
    if (speed > p_.v_ht_m_per_s + p_.v_hysteresis_m_per_s) s_.fast = true;
  }

  const Vec3 hand_rotated = R_ * h_p_a;  // h_p'_a (4.26)

  // Scaling control (4.27), bounded; the origin compensates the change about the cursor. The
  // contraction (k_sn branch) runs only down to the ORIGINAL size k_sc_initial — "scaled down to the
  // original size" (§4.3.2), "returns to the original size" (Fig. 4.12 b) — never past it.
  const double k_old = s_.k_sc;
  double k_new = k_old;
  if (p_.scaling_enabled) {
    if (s_.fast) k_new = std::min(k_old + p_.k_sp_per_m * speed * dt, p_.k_sc_max);
    else if (k_old > k_original_) k_new = std::max(k_old + p_.k_sn_per_s * dt, k_original_);
  }
  k_new = std::clamp(k_new, p_.k_sc_min, p_.k_sc_max);
  s_.k_sc_rate = (k_new - k_old) / dt;
  s_.k_sc = k_new;
  s_.origin_world -= (k_new - k_old) * hand_rotated;

  s_.cursor_velocity_world = s_.k_sc * (R_ * s_.hand_velocity);

  // Drifting control (4.28): the origin follows the cursor's own velocity when the hand is fast.
  Vec3 origin_rate = Vec3::Zero();
  if (p_.drifting_enabled && s_.fast) origin_rate += p_.k_dp * s_.cursor_velocity_world;

  // Edge-motion control (4.29): near the edge of the device workspace the origin moves at k_em in
  // the direction the grip is pushed (from the workspace centre), so the cursor keeps moving.
  const double reach = h_p_a.norm();
  s_.edge_active = p_.edge_motion_enabled && reach > p_.edge_fraction * p_.workspace_radius_m && reach > 0.0;
  if (s_.edge_active) origin_rate += p_.k_em_m_per_s * (hand_rotated / reach);

  s_.origin_world += origin_rate * dt;
  s_.cursor_world = s_.origin_world + s_.k_sc * hand_rotated;  // (4.25)
  s_.direction_world = R_ * h_n_a;                             // (4.24)
  if (!s_.cursor_world.allFinite() || !s_.origin_world.allFinite() || !s_.hand_velocity.allFinite()) {
    s_ = before;  // refuse the tick, hold the last good state
    last_h_p_a_ = before_sample;
    have_sample_ = before_have;
    return Status::NonFiniteState;
  }
  return Status::Ok;
}

}  // namespace vf2::haptic
