#pragma once
// The force laws of VF²: attractive force and moment (3.27)–(3.35), the sigmoid repulsion of the
// swept-sphere fields (3.53)/(3.66)/(3.71), ellipsoid bounding (3.37)–(3.46) and the field depth Er
// (3.54)–(3.59). Pure functions of their arguments; SI units (m, rad, N, N·m).
#include "vf2/core/types.hpp"

namespace vf2::field {

inline constexpr double kDefaultEpsilon0 = 0.0001;  // ε0 of (3.28)/(3.29), as in the thesis
// The one parameter set of (3.28)/(4.7) (`vf2.k_att1_n`, `vf2.k_s_per_m`): the controller's attractive
// force and the haptic loop's (haptic::AttractiveParams defaults to the same numbers).
inline constexpr double kDefaultKAtt1 = 5.0;  // N
inline constexpr double kDefaultKs = 200.0;   // 1/m

// ---- Attractive Force method -------------------------------------------------------------------
struct AttractiveParams {
  double k_att1 = kDefaultKAtt1;  // N, amplitude limit of f_att (3.28)
  double k_att2 = 1.0;       // N·m, amplitude limit of σ_att (3.29)
  double k_s = kDefaultKs;   // 1/m, slope of the position sigmoid (Fig. 3.6): half amplitude at 46 mm
  double k_s_orient = 40.0;  // 1/rad, slope of the orientation sigmoid (the K_s of (3.29)): half at 13°
  // 1/m, the slope of (3.28) for the spot while it is held (Targets::spot_held: the operator turns the
  // nozzle about it, (4.8)–(4.10), or sets the stream length). At k_s the sigmoid gives < 1 % of K_att
  // below ln(1/(99 ε0))/K_s (23 mm at 200 /m): the spot would slide that far while the other points turn
  // the nozzle. 2000 /m: 2.3 mm. Same K_att, so (4.36) holds a fortiori (README-field.md).
  double k_s_held = 2000.0;
  // Full (three-point) targets: the amplitude of the attraction on frames 12 and 11 ((3.35), (4.17)–(4.19))
  // as a fraction of K_att. 1 = the thesis's equal pulls ("moved by the sum of the forces").
  double axis_point_weight = 1.0;
  double epsilon0 = kDefaultEpsilon0;
};

// |f_att| of (3.28) for a distance ‖p_e − p_t‖ = `distance` (m): K_att1 / (1 + e^{−K_s d} / ε0).
[[nodiscard]] double attractive_magnitude(double distance, double k_att, double k_s, double epsilon0);

// f_att of (3.28), pointing from p_e TOWARD p_t (the printed (p_e − p_t) direction would push the
// end-effector away; the thesis's text and Fig. 3.5 say the force pulls, so the behaviour wins).
[[nodiscard]] Vec3 attractive_force(const Vec3& p_e, const Vec3& p_t, const AttractiveParams& k);
// The same with the gains spelled out: the one implementation of (3.28)/(4.7), also behind haptic::attractive_force.
[[nodiscard]] Vec3 attractive_force(const Vec3& p_e, const Vec3& p_t, double k_att, double k_s, double epsilon0);

// σ_att of (3.29): a moment about n_e × n_t that turns n_e toward n_t. The angle is taken with atan2
// (equal to the printed sin⁻¹‖n_e × n_t‖ up to 90°, and still correct beyond). For opposite vectors the
// axis is any unit vector perpendicular to n_e (chosen deterministically).
[[nodiscard]] Vec3 attractive_moment(const Vec3& n_e, const Vec3& n_t, const AttractiveParams& k);

// F_att = [σ_att; f_att] of (3.27); with `use_orientation` false, (3.30): [0; f_att].
[[nodiscard]] Vec6 attractive_wrench(const Vec3& p_e, const Vec3& p_t, const Vec3& n_e, const Vec3& n_t,
                                     bool use_orientation, const AttractiveParams& k);

// Linear stiffness that approximates (3.28) near the target, (4.30): E_af = K_att K_s / 13.8.
[[nodiscard]] constexpr double attractive_elastic_modulus(double k_att, double k_s) { return k_att * k_s / 13.8; }
// (4.36): the smallest K_f that keeps the field's potential energy above the attractive one.
[[nodiscard]] constexpr double min_repulsive_gain(double k_att, double k_s, double separation, double er) {
  return k_s * k_att * separation * separation / (13.8 * er);
}

// (3.33): the target of the second point, l_s behind the first along the desired direction n_t.
[[nodiscard]] Vec3 stream_target(const Vec3& p_t1, const Vec3& n_t_unit, double l_s);

// Target of the third point for full 6-DOF control (3.34) that satisfies (3.35) exactly: the current
// offset v = p_e3 − p_e2 is split into its component along the link axis n_e and its perpendicular
// part; the target keeps both lengths, with the axis replaced by n_t and the perpendicular direction by
// `roll_reference` made perpendicular to n_t. A roll reference parallel to n_t (or zero) keeps the
// current roll: the perpendicular of v itself is used.
[[nodiscard]] Vec3 roll_target(const Vec3& p_t2, const Vec3& n_t_unit, const Vec3& p_e2, const Vec3& p_e3,
                               const Vec3& n_e_unit, const Vec3& roll_reference);

// ---- Repulsive fields ---------------------------------------------------------------------------
// The sigmoid of (3.53)/(3.66)/(3.71): K_f − K_f / (1 + e^{−10 (d0 − Er/2) / Er}) for d0 < Er, 0 beyond
// D_max (d0 ≥ Er). d0 = distance to the surface of D_min (negative inside). Er must be > 0.
[[nodiscard]] double repulsive_magnitude(double d0, double er, double k_f);

// (3.53): the force on the link at the axis point p_cl3, along (p_cl3 − p_obs). If the obstacle point
// lies on the axis the direction is undefined; `fallback_dir` (unit) is used then.
[[nodiscard]] Vec3 repulsive_force(const Vec3& p_cl3, const Vec3& p_obs, double d0, double er, double k_f,
                                   const Vec3& fallback_dir);

// Ellipsoid bounding, (3.39)–(3.46).
struct EllipsoidField {
  double cx = 0.0;          // (3.41)
  double d_min = 0.0;       // (3.39)
  double d_max = 0.0;       // (3.40)
  Vec3 p_cl3 = Vec3::Zero();  // (3.43), clamped to the axis segment
  double magnitude = 0.0;   // (3.45), 0 outside D_max
};
[[nodiscard]] double ellipsoid_ratio(const Vec3& p_obs, const Vec3& a, const Vec3& b);  // Cx of (3.41)
[[nodiscard]] EllipsoidField ellipsoid_field(const Vec3& p_obs, const Vec3& a, const Vec3& b, double k_p,
                                             double er, double k_f);
// Largest distance of a point of the D_max ellipsoid from its axis segment: sqrt(D² − L²)/2 with
// D = (K_p + Er) L — used to bound the search region of an EB link.
[[nodiscard]] double ellipsoid_reach(double axis_length, double k_p, double er);

// EB's K_p and Er in the units (3.39), (3.40) and (3.45) use them — both are ratios to the axis length L —
// from a link described like an SSB capsule (radius r_c and a field depth in metres):
//  * K_p: `k_p` as configured, or, when `k_p` is 0, derived as 1 + 2 r_c/L, the smallest K_p whose D_min
//    covers the capsule of radius r_c around the axis (‖R1‖ + ‖R2‖ is largest on the capsule at its
//    end-cap tips, where it is L + 2 r_c; the semi-minor axis is then √(r_c(L + r_c)) ≥ r_c);
//  * Er: 2·er_m/L, so D_max lies er_m beyond D_min along the axis and farther everywhere else (the
//    semi-minor axis grows faster than the semi-major one), and (3.45) is (3.53) with
//    d0 = (‖R1‖ + ‖R2‖ − d_min)/2, the gap along the major axis.
// L must be > 0.
struct EllipsoidShape {
  double k_p = 0.0;    // (3.39)
  double er = 0.0;     // the Er of (3.40)/(3.45), a ratio
  double d_min = 0.0;  // (3.39), m
  double d_max = 0.0;  // (3.40), m
};
[[nodiscard]] EllipsoidShape ellipsoid_shape(double axis_length, double k_p, double radius, double er_m);
// The smallest K_p whose D_min covers a capsule of radius r_c around an axis of length L: 1 + 2 r_c/L.
[[nodiscard]] constexpr double ellipsoid_cover_k_p(double axis_length, double radius) {
  return 1.0 + 2.0 * radius / axis_length;
}

// ---- Field depth Er -----------------------------------------------------------------------------
enum class ErMode : std::uint8_t {
  Fixed,             // Er = er_fixed
  EndEffectorSpeed,  // (3.54): Er = k_Er ‖ṗ_e‖ / Ve_max
  JointVelocity,     // (3.57)–(3.59): per joint, Er_j = k_Er |q̇_j| / |q̇max_j|
  ApproachSpeed,     // ours: (3.54) with the speed at which each link's closest point approaches its
                     // obstacle point in place of ‖ṗ_e‖ (the field deepens only while closing in: passive)
};
struct ErParams {
  ErMode mode = ErMode::EndEffectorSpeed;
  double er_fixed = 0.10;  // m
  double k_er = 0.20;      // m at full speed
  double ve_max = 0.25;    // m/s, Ve_max
  double er_min = 0.05;    // m, floor: (3.54) is 0 at rest and (3.53) divides by Er
  double er_max = 0.25;    // m, ceiling: bounds the search radius known at init
  // m/s, approach_speed only: the fastest a capsule's carried depth deepens toward (3.54) of its approach
  // speed; it shallows at once (0: afresh every tick, the force then steps with the speed). README-field.md.
  double er_rate = 2.0;
};
// (3.54), clamped to [er_min, er_max].
[[nodiscard]] double er_from_speed(double ee_speed, const ErParams& p);
// (3.57)–(3.59) with q̇max from (3.59) using the linear rows of the end-effector Jacobian; each entry
// clamped to [er_min, er_max]; joints with ‖J q̇‖ or |q̇max_j| ≈ 0 get er_min.
[[nodiscard]] JointVec er_from_joint_velocity(const Jacobian& j_ee, const JointVec& qdot, const ErParams& p);

}  // namespace vf2::field
