#pragma once
// Haptic force generation (§4.2): attractive forces that drive the robot toward the haptic cursor and
// the virtual-spring force fed back to the operator.
//
// Sign conventions (see core/README-haptic.md):
//  * An attractive force acts on a point of the robot and points from that point TOWARD its target
//    (the cursor). The thesis prints (p_e − p_a)/‖p_e − p_a‖ in (4.7); read literally that pushes the
//    end-effector away from the cursor, so the unit vector is taken as (p_a − p_e)/‖p_a − p_e‖.
//  * The haptic spring force acts on the grip and pulls the cursor toward the robot:
//    F_h = k_vir·(p_e − p_a) (4.5), exactly as printed.
//  * A haptic moment rotates the stylus direction n_a toward the robot's n_e (axis n_a × n_e).
//  * |f_att| = K_att / (1 + e^{−K_s·d}/ε0) (4.7, 3.28): ≈ K_att·ε0 at d = 0, 99 % of K_att at
//    K_s·d = ln(99/ε0) ≈ 13.8 for ε0 = 1e-4 — the 13.8 of (4.30), which is how the OCR-garbled
//    exponent of (3.28) was read.
#include <array>
#include <cstdint>

#include "vf2/core/field/forces.hpp"
#include "vf2/core/types.hpp"

namespace vf2::haptic {

// (4.7) is (3.28): one parameter set and one implementation (field::attractive_magnitude/attractive_force).
// The defaults are the controller's (`vf2.k_att1_n`, `vf2.k_s_per_m`, `vf2.epsilon0`); the configuration
// reader fills this struct from those keys (the former `haptic.k_att_N`/`k_s_per_m`/`eps0`, 20 N and
// 400 /m that drove nothing in the runtime, are refused with their replacement named).
struct AttractiveParams {
  double k_att_N = field::kDefaultKAtt1;  // K_att: saturation magnitude of the attractive force, N
  double k_s_per_m = field::kDefaultKs;   // K_s: steepness, 1/m (half force at ln(1/ε0)/K_s = 46 mm)
  double eps0 = field::kDefaultEpsilon0;  // ε0 (Fig. 3.6, §4.4.1)
};

// (4.7) magnitude for a distance d ≥ 0, N (field::attractive_magnitude).
[[nodiscard]] double attractive_magnitude(double distance_m, const AttractiveParams& p);
// (4.6–4.7) δ_a(point, target): force on `point` toward `target`; zero when they coincide (field::attractive_force).
[[nodiscard]] Vec3 attractive_force(const Vec3& point, const Vec3& target, const AttractiveParams& p);
// (4.30) the linear estimate of the attractive force's stiffness, E_af = K_att·K_s/13.8, N/m.
[[nodiscard]] double attractive_stiffness(const AttractiveParams& p);

// ---------------------------------------------------------------- 3-DOF device (Novint Falcon) ----
struct ThreeDofParams {
  AttractiveParams attractive{};
  double k_vir_N_per_m = 40.0;  // virtual spring, world metres → N
  // After a mode switch the cursor is re-seated on the point it now controls (no force step from the
  // distance between the two points); the offset then decays with this time constant, s (0 = at once).
  // The spring force the operator felt before the switch is carried over and decays with the same
  // time constant, so the force does not step either (a switch changes which spring of (4.5)/(4.10)
  // is rendered).
  double offset_decay_s = 0.5;
};

struct ThreeDofRobot {
  Vec3 p_e1 = Vec3::Zero();  // the blasting spot (end of the stream, the end-effector) 0_p_e1
  Vec3 p_e2 = Vec3::Zero();  // a second point on the end-effector link (nozzle/wrist side) 0_p_e2
};

struct ThreeDofResult {
  bool orientation_mode = false;    // grip button held: (4.8–4.10) instead of (4.5–4.7)
  Vec3 target1 = Vec3::Zero();      // target of p_e1: the cursor, or the locked 0_p_t
  Vec3 target2 = Vec3::Zero();      // target of p_e2 (orientation mode only)
  Vec3 f_att1 = Vec3::Zero();       // on p_e1, world N
  Vec3 f_att2 = Vec3::Zero();       // on p_e2, world N (zero in position mode)
  Vec3 f_h_world = Vec3::Zero();    // haptic spring force, world N (4.5 / 4.10)
};

class ThreeDofForceGenerator {
 public:
  ThreeDofForceGenerator() = default;
  explicit ThreeDofForceGenerator(const ThreeDofParams& p) : p_(p) {}
  void configure(const ThreeDofParams& p) { p_ = p; reset(); }
  void reset();
  // `cursor_world` = 0_p_a from the workspace mapping; `grip_button` held = orientation control.
  [[nodiscard]] ThreeDofResult update(const Vec3& cursor_world, const ThreeDofRobot& robot, bool grip_button,
                                      double dt);
  [[nodiscard]] const Vec3& offset() const { return offset_; }

 private:
  ThreeDofParams p_{};
  bool orientation_ = false;
  bool started_ = false;
  Vec3 locked_target_ = Vec3::Zero();  // 0_p_t of (4.8)
  Vec3 offset_ = Vec3::Zero();         // cursor re-seat offset, decays in position mode
  Vec3 force_carry_ = Vec3::Zero();    // F_h before the last switch minus after it, decays
  Vec3 last_f_h_ = Vec3::Zero();       // F_h of the last update
};

// ---------------------------------------------------------------- 6-DOF device (Phantom Omni) -----
struct SixDofParams {
  AttractiveParams attractive{};
  double k_vir_N_per_m = 40.0;
  double k_torsion_Nm_per_rad = 0.2;  // σ_h of (4.16); the thesis reuses k_vir, its units differ
  // l_s of (4.17): p_a2 = p_a1 − n_a·l_s is the target of p_e2, so l_s is measured from the spot back to
  // p_e2 — with p_e2 = frame 12 (the bend) that is 97 mm + the stream length, not the stream length alone.
  double stream_length_m = 0.3;
};

struct SixDofRobot {
  Vec3 p_e1 = Vec3::Zero();  // blast spot (0_p_13)
  Vec3 p_e2 = Vec3::Zero();  // on the stream axis: frame 12, the nozzle bend (the thesis's 0_p_11, README-field.md)
  Vec3 p_e3 = Vec3::Zero();  // off the axis: frame 11, above the bend (the thesis's 0_p_10)
  Mat3 R_e = Mat3::Identity();  // end-effector link orientation; n_e = R_e·[0 0 1]ᵀ (3.26)
};

struct SixDofCursor {
  Vec3 p_a1 = Vec3::Zero();          // stylus tip, world
  Mat3 R_a = Mat3::Identity();       // 0_R_h · h_R_a: stylus orientation in the world; n_a = third column (4.4)
};

struct SixDofResult {
  std::array<Vec3, 3> targets{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};     // 0_p_a1..3 (4.17, 4.18)
  std::array<Vec3, 3> f_att{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};       // (4.19), on p_e1..3, world
  std::array<Vec3, 3> f_h{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};         // (4.20), on the stylus at p_a1..3, world
  Vec3 force_world = Vec3::Zero();   // f_h1 + f_h2 + f_h3 (4.21)
  Vec3 moment_world = Vec3::Zero();  // σ_h2 + σ_h3 about the stylus tip (4.21)
  Vec3 torsion_world = Vec3::Zero(); // σ_h of the torsion spring (4.16)
  double misalignment_rad = 0.0;     // angle between n_a and n_e
};

// Three control points and three springs (4.17–4.21), plus the torsion spring (4.16).
[[nodiscard]] SixDofResult six_dof_forces(const SixDofCursor& cursor, const SixDofRobot& robot,
                                          const SixDofParams& p);
// (4.16) alone: σ_h = k·θ·(n_a × n_e)/‖n_a × n_e‖ with θ the angle between them (atan2 of ‖×‖ and ·,
// equal to the printed asin(‖n_e × n_a‖/‖n_e‖) up to 90° and correct beyond it).
[[nodiscard]] Vec3 torsion_moment(const Vec3& n_a, const Vec3& n_e, double k_torsion);

// ---------------------------------------------------------------- to the device -------------------
enum class DeviceKind : std::uint8_t {
  ThreeDof,        // 3-DOF position, 3-DOF force (Falcon)
  SixDofForce3,    // 6-DOF position, 3-DOF force (Phantom Omni): moments cannot be rendered
  SixDofForce6,    // 6-DOF position and force
};

struct DeviceWrench {
  Vec3 force = Vec3::Zero();            // device frame, N
  Vec3 moment = Vec3::Zero();           // device frame, N·m (zero unless the device renders it)
  Vec3 unrendered_moment = Vec3::Zero();  // device frame: a moment the device cannot show, reported
  bool moment_dropped = false;          // true when unrendered_moment is not zero
};

// World wrench → device frame through the inverse of the workspace rotation (4.26): v_dev = 0_R_cᵀ v.
[[nodiscard]] DeviceWrench to_device(const Vec3& force_world, const Vec3& moment_world, const Mat3& R_world_from_device,
                                     DeviceKind kind);

}  // namespace vf2::haptic
