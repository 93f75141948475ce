#pragma once
// Haptic Force-Speed Control (§5.4, Fig. 5.22b).
//
// The XHM model (5.23) gives the speed v_a the operator can hold at the wanted accuracy (Z_ac) for the
// force F_h felt now. When the end-effector moves faster than that, an extra force
//     F_hf = k_hf · (G_h‖0ṗ_e‖ − G_h·v_a)
// is added against the cursor's motion, so the hand slows toward v_a.
//
// Frames, where the thesis is silent: (5.23) is evaluated with the TASK path width φ and the control
// scale G_x of (5.11), so v_a is a task-space (world) speed, compared with ‖0ṗ_e‖; the difference is
// brought to the hand by G_h = 1/k_sc (5.10), so k_hf is in N per (m/s) of HAND speed. With G_x = G_h = 1
// (the thesis's 2D test) this is exactly Fig. 5.22b's G_h‖ṗ_e‖ − v_a.
// F_h in (5.23) is the magnitude of the spring force of this tick (before F_hf is added), in newtons.
// "Against the cursor's motion": the direction is the end-effector's velocity brought to the device
// frame (the cursor follows the end-effector through the spring; the grip's own filtered velocity
// carries the operator's tremor, and opposing it turned F_hf into a disturbance in the lockstep runs).
#include "vf2/core/haptic/human_factors.hpp"
#include "vf2/core/types.hpp"

namespace vf2::haptic {

struct HfscParams {
  bool enabled = true;
  double k_hf_N_per_mps = 1500.0;  // gain on the hand-speed excess, N/(m/s): 60 N per task m/s at k_sc = 25
  double path_width_m = 0.04;    // φ of the task, m (§5.4.2: 20–80 mm)
  XhmParams xhm{};               // k_pw, σ0, b, G_x, Z_ac
  // Largest HFSC force, N, before the device limits (which still apply after it).
  double max_force_N = 0.5 * kKgfToN;
};

struct HfscResult {
  Vec3 force_device = Vec3::Zero();  // F_hf, device frame, N
  double allowed_speed = 0.0;        // v_a of (5.23), task m/s
  double speed = 0.0;                // ‖0ṗ_e‖, task m/s
  bool active = false;               // speed > v_a
};

// `spring_force_N`: ‖F_h‖ of this tick; `ee_velocity_world`: 0ṗ_e; `k_sc`: the current workspace scale;
// `R_world_from_device`: 0_R_c.
[[nodiscard]] HfscResult hfsc_force(const HfscParams& p, double spring_force_N, const Vec3& ee_velocity_world,
                                    double k_sc, const Mat3& R_world_from_device);

}  // namespace vf2::haptic
