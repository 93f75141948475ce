// Force laws against hand-worked values: (3.28), (3.29), (3.33), (3.35), (3.39)–(3.46), (3.53),
// (3.54), (3.57)–(3.59), (4.30), (4.36).
#include <catch2/catch.hpp>

#include <cmath>

#include "vf2/core/field/forces.hpp"

using vf2::Vec3;
using namespace vf2::field;

TEST_CASE("field: f_att (3.28) magnitude by hand, direction pulls toward the target") {
  AttractiveParams k;
  k.k_att1 = 10.0;
  k.k_s = 50.0;
  // d = 0.1 m: e^{-5} / 1e-4 = 67.379; 10 / 68.379 = 0.146244
  const Vec3 pe(1, 2, 3), pt(1.1, 2, 3);
  const Vec3 f = attractive_force(pe, pt, k);
  CHECK(f.norm() == Approx(10.0 / (1.0 + std::exp(-5.0) / 1e-4)));
  CHECK(f.norm() == Approx(0.146244).epsilon(1e-5));
  CHECK(f.x() > 0.0);  // toward p_t
  CHECK(f.y() == 0.0);
  // Far away the force saturates at K_att1; at the target it vanishes (10 / 10001).
  CHECK(attractive_magnitude(10.0, 10.0, 50.0, 1e-4) == Approx(10.0));
  CHECK(attractive_magnitude(0.0, 10.0, 50.0, 1e-4) == Approx(10.0 / 10001.0));
  CHECK(attractive_force(pe, pe, k).norm() == 0.0);
  // Half amplitude where e^{-K_s d} = ε0: d = ln(1e4)/K_s.
  CHECK(attractive_magnitude(std::log(1e4) / 50.0, 10.0, 50.0, 1e-4) == Approx(5.0));
}

TEST_CASE("field: σ_att (3.29) turns n_e toward n_t") {
  AttractiveParams k;
  k.k_att2 = 3.0;
  k.k_s_orient = 10.0;
  const Vec3 ne = Vec3::UnitX();
  const Vec3 nt = Vec3(std::cos(0.3), std::sin(0.3), 0.0);  // 0.3 rad about +z
  const Vec3 s = attractive_moment(ne, nt, k);
  CHECK(s.normalized().z() == Approx(1.0));
  CHECK(s.norm() == Approx(3.0 / (1.0 + std::exp(-3.0) / 1e-4)));
  // Applying the moment for a small step turns n_e toward n_t.
  const Vec3 ne2 = Eigen::AngleAxisd(0.01, s.normalized()) * ne;
  CHECK(std::acos(ne2.dot(nt)) < 0.3);
  // Beyond 90° the angle keeps growing (atan2), the printed sin⁻¹ would fold it back.
  const Vec3 nt_far = Vec3(std::cos(2.5), std::sin(2.5), 0.0);
  CHECK(attractive_moment(ne, nt_far, k).norm() == Approx(3.0 / (1.0 + std::exp(-25.0) / 1e-4)));
  // Aligned: zero; opposite: full-size moment about some axis ⟂ n_e.
  CHECK(attractive_moment(ne, ne, k).norm() == 0.0);
  const Vec3 opp = attractive_moment(ne, -ne, k);
  CHECK(opp.norm() > 2.9);
  CHECK(std::abs(opp.normalized().dot(ne)) < 1e-12);
  // (3.30): without orientation the wrench has no moment.
  const auto w = attractive_wrench(Vec3::Zero(), Vec3(1, 0, 0), ne, nt, false, k);
  CHECK(w.head<3>().norm() == 0.0);
  CHECK(w.tail<3>().x() > 0.0);
}

TEST_CASE("field: two- and three-point targets (3.33), (3.35)") {
  const Vec3 pt1(1, 0, 1.5);
  const Vec3 nt = Vec3(1, 0, 0);
  CHECK((stream_target(pt1, nt, 0.3) - Vec3(0.7, 0, 1.5)).norm() < 1e-15);
  // A bent nozzle: p_e2 on the axis, p_e3 off it.
  const Vec3 pe2(0, 0, 0), ne(0, 0, 1), pe3(0.05, 0.02, -0.09);
  const Vec3 pt2 = stream_target(pt1, nt, 0.3);
  const Vec3 pt3 = roll_target(pt2, nt, pe2, pe3, ne, Vec3(0, 0, 1));
  CHECK((pt3 - pt2).norm() == Approx((pe3 - pe2).norm()).epsilon(1e-14));  // (3.35)
  // Same axial component, the perpendicular part along the roll reference.
  CHECK((pt3 - pt2).dot(nt) == Approx((pe3 - pe2).dot(ne)));
  const Vec3 perp = (pt3 - pt2) - (pt3 - pt2).dot(nt) * nt;
  CHECK(perp.normalized().z() == Approx(1.0));
  // No reference: keeps the current perpendicular direction and still satisfies (3.35).
  const Vec3 pt3b = roll_target(pt2, nt, pe2, pe3, ne, Vec3::Zero());
  CHECK((pt3b - pt2).norm() == Approx((pe3 - pe2).norm()));
}

TEST_CASE("field: SSB sigmoid repulsion (3.53) by hand") {
  const double kf = 10.0, er = 0.1;
  // d0 = 0 (on D_min): 10 − 10/(1+e^5) = 9.93307
  CHECK(repulsive_magnitude(0.0, er, kf) == Approx(10.0 - 10.0 / (1.0 + std::exp(5.0))));
  CHECK(repulsive_magnitude(0.0, er, kf) == Approx(9.93307).epsilon(1e-5));
  CHECK(repulsive_magnitude(0.05, er, kf) == Approx(5.0));                       // mid-field
  CHECK(repulsive_magnitude(0.0999, er, kf) == Approx(10.0 - 10.0 / (1.0 + std::exp(-4.99))));
  CHECK(repulsive_magnitude(0.1, er, kf) == 0.0);                                // on D_max and beyond
  CHECK(repulsive_magnitude(0.5, er, kf) == 0.0);
  CHECK(repulsive_magnitude(-0.05, er, kf) > 9.99);                              // inside D_min
  CHECK(repulsive_magnitude(0.01, 0.0, kf) == 0.0);                              // Er = 0 refused
  // Direction from the obstacle to the axis point.
  const Vec3 f = repulsive_force(Vec3(0, 0, 1), Vec3(0, 0, 0.9), 0.05, er, kf, Vec3::UnitX());
  CHECK(f.z() == Approx(5.0));
  const Vec3 g = repulsive_force(Vec3(0, 0, 1), Vec3(0, 0, 1), -0.1, er, kf, Vec3::UnitX());
  CHECK(g.x() > 9.9);  // obstacle on the axis: fallback direction
}

TEST_CASE("field: ellipsoid bounding (3.39)–(3.46) by hand") {
  const Vec3 a(0, 0, 0), b(0.4, 0, 0);
  // Obstacle 0.15 above the middle: R1 = R2 = sqrt(0.2² + 0.15²) = 0.25 → Cx = 0.5/0.4 = 1.25
  const auto f = ellipsoid_field(Vec3(0.2, 0.15, 0), a, b, 1.05, 0.4, 10.0);
  CHECK(f.cx == Approx(1.25));
  CHECK(f.d_min == Approx(1.05 * 0.4));
  CHECK(f.d_max == Approx(1.45 * 0.4));
  CHECK((f.p_cl3 - Vec3(0.2, 0, 0)).norm() < 1e-15);  // (3.43): orthogonal projection
  // (3.45): 10 − 10/(1+e^{−10(1.25−1.05−0.2)/0.4}) = 10 − 10/2 = 5
  CHECK(f.magnitude == Approx(5.0));
  CHECK(ellipsoid_field(Vec3(0.2, 1.0, 0), a, b, 1.05, 0.4, 10.0).magnitude == 0.0);  // outside D_max
  // Reach of D_max from its axis: sqrt(D² − L²)/2, D = 1.45·0.4.
  CHECK(ellipsoid_reach(0.4, 1.05, 0.4) == Approx(0.5 * std::sqrt(0.58 * 0.58 - 0.16)));
}

TEST_CASE("field: Er from end-effector speed (3.54) with floor and ceiling") {
  ErParams p;
  p.k_er = 0.2;
  p.ve_max = 0.25;
  p.er_min = 0.05;
  p.er_max = 0.25;
  CHECK(er_from_speed(0.0, p) == 0.05);            // at rest (3.54) is 0: the floor holds
  CHECK(er_from_speed(0.125, p) == Approx(0.1));   // 0.2 · 0.125 / 0.25
  CHECK(er_from_speed(10.0, p) == 0.25);
}

TEST_CASE("field: Er from joint velocity (3.57)–(3.59) by hand") {
  ErParams p;
  p.k_er = 0.2;
  p.ve_max = 0.5;
  p.er_min = 0.01;
  p.er_max = 1.0;
  vf2::Jacobian j = vf2::Jacobian::Zero();
  j(3, 0) = 1.0;  // v_x = q̇1
  j(4, 1) = 2.0;  // v_y = 2 q̇2
  vf2::JointVec qd = vf2::JointVec::Zero();
  qd[0] = 0.3;
  qd[1] = 0.2;
  // J q̇ = (0.3, 0.4, 0), ‖·‖ = 0.5; q̇max = Jᵀ J q̇ / 0.5 · 0.5 = (0.3, 0.8, 0…)
  const auto er = er_from_joint_velocity(j, qd, p);
  CHECK(er[0] == Approx(0.2 * 0.3 / 0.3));
  CHECK(er[1] == Approx(0.2 * 0.2 / 0.8));
  CHECK(er[2] == 0.01);  // joint without effect on ṗ_e: floor
  const auto rest = er_from_joint_velocity(j, vf2::JointVec::Zero(), p);
  CHECK(rest.maxCoeff() == 0.01);
}

TEST_CASE("field: E_af (4.30) and the K_f constraint (4.36)") {
  CHECK(attractive_elastic_modulus(13.8, 2.0) == Approx(2.0));
  // K_f ≥ K_s K_att ‖p_e − p_t‖² / (13.8 Er): 50·20·0.3²/(13.8·0.1) = 65.217
  CHECK(min_repulsive_gain(20.0, 50.0, 0.3, 0.1) == Approx(90.0 / 1.38));
  // (4.31) with (4.30) is (4.32): μ = K_s K_att d² / 27.6.
  const double e = attractive_elastic_modulus(20.0, 50.0);
  CHECK(0.5 * e * 0.09 == Approx(50.0 * 20.0 * 0.09 / 27.6));
}
