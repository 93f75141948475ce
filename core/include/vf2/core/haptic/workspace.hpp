#pragma once
// Workspace mapping (§4.3): the small device workspace mapped onto the robot's large one.
//
//   0_p_a = 0_p_h + k_sc · 0_R_c · h_p_a                                  (4.25, 4.26)
//   0_R_h = 0_R_c = Rz(yaw) · Rx(pitch) · Ry(roll)                        (4.22)
//   0_n_a = 0_R_c · h_n_a (6-DOF), 0 (3-DOF)                              (4.24)
//   scaling  dk_sc/dt = k_sp·‖h_v_a‖ if ‖h_v_a‖ > v_ht (up to k_sc_max),
//            k_sn (< 0) otherwise, down to the ORIGINAL size k_sc_initial and no further             (4.27)
//   drifting d0_p_h/dt = k_dp·0_v_a when fast                                                          (4.28)
//   edge     d0_p_h/dt = k_em·(direction of the grip from the workspace centre) when
//            ‖h_p_a‖ > edge_fraction·‖h_p_a,max‖                                                      (4.29)
//
// Continuity: whenever k_sc changes by Δk the origin is moved by −Δk·0_R_c·h_p_a in the same tick,
// so the change of scale alone never moves the cursor in the world (scaling happens about the cursor).
// This is the exact form of what the second branch of (4.28) does approximately. The cursor then moves
// only by the hand's own motion (times k_sc) and by the drift/edge velocities, both bounded per tick.
//
// Cursor speed: the grip position is encoder-quantised (Falcon ≥ 400 dpi, ≈ 63.5 µm per count), so the
// raw difference quotient is a train of spikes of 0.0635 m/s at 1 kHz. The speed used by (4.27)/(4.28)
// is the difference quotient through a first-order low-pass with cut-off f_c (default 15 Hz: group delay
// 1/(2π f_c) ≈ 10.6 ms, one-count spike attenuated to 1−e^{−2π f_c dt} ≈ 9 %), compared against v_ht
// with a hysteresis band ±v_hyst so a speed hovering at v_ht does not toggle the branch every tick.
// All thresholds use the HAND speed ‖h_v_a‖ (the thesis writes ‖0ṗ_a‖ in (4.28); one threshold on one
// speed keeps (4.27) and (4.28) switching together).
//
// Bounded hand speed: the raw difference quotient is clamped in magnitude to max_hand_speed_m_per_s (the
// fastest physical grip motion, the force limiter's max_device_speed_m_per_s) before the low-pass, so
// the filtered speed never exceeds it either (a convex combination of bounded vectors). What (4.27) and
// (4.28) integrate from one grip step is then at most max_hand_speed·dt of hand travel: a sensor jump
// cannot move the origin further than a hand moving at the physical limit for that tick would.
#include <cstdint>

#include "vf2/core/types.hpp"

namespace vf2::haptic {

struct WorkspaceParams {
  // Observer camera orientation (4.22), rad: about z, x, y respectively.
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  Vec3 initial_origin_m = Vec3::Zero();  // 0_p_h at start, world frame
  double k_sc_initial = 25.0;            // recommended k_sc (§5.2.4, §5.4.2): the original size, where
                                         // the contraction of (4.27) stops
  double k_sc_min = 11.1;                // smallest scale tested in §5.2 (bound of k_sc_initial)
  double k_sc_max = 43.5;                // largest scale tested in §5.2 (bound of the expansion)
  double k_sp_per_m = 200.0;             // expansion coefficient: dk_sc/dt = k_sp·‖h_v_a‖, 1/m
  double k_sn_per_s = -20.0;             // contraction rate, 1/s, < 0
  double v_ht_m_per_s = 0.05;            // hand-speed threshold
  double v_hysteresis_m_per_s = 0.005;   // ± band around v_ht
  double k_dp = 0.5;                     // drift rate, dimensionless, ≥ 0
  double k_em_m_per_s = 0.1;             // edge-motion speed of the origin, world m/s
  double edge_fraction = 0.9;            // (4.29): 90 % of the device workspace
  double workspace_radius_m = 0.05;      // ‖h_p_a,max‖: Falcon ≈ 100 mm cube → 50 mm from its centre
  double filter_cutoff_hz = 15.0;        // cursor-speed low-pass cut-off
  // Bound of the hand speed fed to (4.27)/(4.28), m/s (> 0; a non-positive or non-finite value disables
  // the bound). HapticLoop sets it from ForceLimitParams::max_device_speed_m_per_s: one physical fact.
  double max_hand_speed_m_per_s = 3.0;
  bool scaling_enabled = true;
  bool drifting_enabled = true;
  bool edge_motion_enabled = true;
};

// (4.22) as printed: Rz(yaw)·Rx(pitch)·Ry(roll).
[[nodiscard]] Mat3 camera_rotation(double yaw_rad, double pitch_rad, double roll_rad);

struct WorkspaceState {
  Vec3 cursor_world = Vec3::Zero();        // 0_p_a, m
  Vec3 direction_world = Vec3::Zero();     // 0_n_a (zero for a 3-DOF device)
  Vec3 origin_world = Vec3::Zero();        // 0_p_h, m
  Vec3 hand_velocity = Vec3::Zero();       // filtered h_v_a, device frame, m/s
  Vec3 cursor_velocity_world = Vec3::Zero();  // k_sc·0_R_c·h_v_a, m/s (without the drift term)
  double k_sc = 25.0;
  double k_sc_rate = 0.0;                  // dk_sc/dt applied this tick, 1/s
  bool fast = false;                       // speed branch of (4.27)/(4.28) after hysteresis
  bool edge_active = false;                // (4.29) active this tick
  [[nodiscard]] double g_h() const { return 1.0 / k_sc; }  // (5.10)
};

class WorkspaceMapper {
 public:
  WorkspaceMapper() = default;
  explicit WorkspaceMapper(const WorkspaceParams& p) { configure(p); }
  void configure(const WorkspaceParams& p);
  void reset();

  // One tick: grip position (device frame, m), optional grip direction h_n_a (zero vector for a 3-DOF
  // device), tick length dt (s). Returns Status::NonFiniteInput (state held) on a NaN/Inf or dt ≤ 0.
  [[nodiscard]] Status update(const Vec3& h_p_a, const Vec3& h_n_a, double dt);

  // Re-targets the origin so the cursor sits at `cursor_world` (used when the controller re-seats the
  // cursor, e.g. on the end-effector whenever Teleop is not running). The next update() seats it on
  // that tick's grip position and restarts the speed filter at rest, so the re-seat never makes the
  // cursor jump however far the grip moved meanwhile; k_sc is kept.
  void place_cursor(const Vec3& cursor_world);

  [[nodiscard]] const WorkspaceState& state() const { return s_; }
  [[nodiscard]] const Mat3& rotation() const { return R_; }  // 0_R_c = 0_R_h
  [[nodiscard]] const WorkspaceParams& params() const { return p_; }
  // World vector → device frame (the inverse rotation of (4.26)).
  [[nodiscard]] Vec3 to_device(const Vec3& world) const { return R_.transpose() * world; }
  [[nodiscard]] Vec3 to_world(const Vec3& device) const { return R_ * device; }

 private:
  WorkspaceParams p_{};
  Mat3 R_ = Mat3::Identity();
  WorkspaceState s_{};
  Vec3 last_h_p_a_ = Vec3::Zero();
  bool have_sample_ = false;
  bool place_pending_ = false;  // place_cursor() since the last update: seat it on the next sample
  double k_original_ = 25.0;    // k_sc_initial clamped into [k_sc_min, k_sc_max]
  Vec3 placed_cursor_ = Vec3::Zero();
};

}  // namespace vf2::haptic
