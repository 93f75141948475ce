// Haptic force generation (4.5)–(4.21) and the device-frame output.
#include <catch2/catch.hpp>

#include <cmath>

#include "vf2/core/haptic/force_generation.hpp"

using namespace vf2;
using namespace vf2::haptic;

TEST_CASE("haptic: (4.7) sigmoid magnitude: ≈ K_att·ε0 at 0, K_att/2 at ln(1/ε0)/K_s, 99 % at 13.8/K_s", "[haptic][force]") {
  AttractiveParams p{10.0, 100.0, 1e-4};
  CHECK(attractive_magnitude(0.0, p) == Approx(10.0 / (1.0 + 1e4)));
  CHECK(attractive_magnitude(std::log(1e4) / 100.0, p) == Approx(5.0));
  CHECK(attractive_magnitude(std::log(99.0 / 1e-4) / 100.0, p) == Approx(9.9));
  CHECK(std::log(99.0 / 1e-4) == Approx(13.8).margin(0.01));  // the 13.8 of (4.30)
  CHECK(attractive_stiffness(p) == Approx(10.0 * 100.0 / 13.8));  // (4.30)
  // Hand value: d = 0.05 m → 10/(1 + e^{−5}/1e-4) = 10/(1 + 67.379) = 0.14624
  CHECK(attractive_magnitude(0.05, p) == Approx(0.146243).epsilon(1e-5));
}

TEST_CASE("haptic: (4.6) attractive force points from the robot point to its target", "[haptic][force]") {
  AttractiveParams p{10.0, 100.0, 1e-4};
  const Vec3 f = attractive_force(Vec3{1, 1, 1}, Vec3{1, 1, 1.2}, p);
  CHECK(f.normalized().isApprox(Vec3::UnitZ(), 1e-12));
  CHECK(f.norm() == Approx(attractive_magnitude(0.2, p)));
  CHECK(attractive_force(Vec3{1, 1, 1}, Vec3{1, 1, 1}, p).isZero(0.0));
}

TEST_CASE("haptic: (4.5) 3-DOF: F_h = k_vir (p_e − p_a) and F_att toward the cursor", "[haptic][force]") {
  ThreeDofParams p;
  p.k_vir_N_per_m = 40.0;
  ThreeDofForceGenerator g(p);
  const ThreeDofRobot robot{Vec3{1.0, 0.0, 0.5}, Vec3{1.0, 0.0, 0.8}};
  const Vec3 cursor{1.1, 0.05, 0.5};
  const ThreeDofResult r = g.update(cursor, robot, false, 1e-3);
  CHECK_FALSE(r.orientation_mode);
  CHECK(r.f_h_world.isApprox(Vec3{-4.0, -2.0, 0.0}, 1e-12));  // 40·(1.0−1.1, 0−0.05, 0)
  CHECK(r.f_att1.normalized().isApprox((cursor - robot.p_e1).normalized(), 1e-12));
  CHECK(r.f_att2.isZero(0.0));
}

TEST_CASE("haptic: (4.8)–(4.10) grip button: orientation control with the blast spot locked", "[haptic][force]") {
  ThreeDofParams p;
  p.k_vir_N_per_m = 40.0;
  p.offset_decay_s = 0.0;
  ThreeDofForceGenerator g(p);
  ThreeDofRobot robot{Vec3{1.0, 0.0, 0.5}, Vec3{1.0, 0.0, 0.8}};
  (void)g.update(Vec3{1.0, 0.0, 0.5}, robot, false, 1e-3);
  // Press: the spot is locked where it is, the cursor now drives p_e2 from where it is.
  ThreeDofResult r = g.update(Vec3{1.0, 0.0, 0.5}, robot, true, 1e-3);
  CHECK(r.orientation_mode);
  CHECK(r.target1.isApprox(robot.p_e1));
  CHECK(r.f_h_world.isZero(1e-12));  // re-seated: no force step at the switch
  // Move the cursor 0.1 m along y: p_e2's target moves with it, F_h = k_vir (p_e2 − target2) (4.10).
  r = g.update(Vec3{1.0, 0.1, 0.5}, robot, true, 1e-3);
  CHECK(r.target2.isApprox(Vec3{1.0, 0.1, 0.8}, 1e-12));
  CHECK(r.f_h_world.isApprox(Vec3{0, -4.0, 0}, 1e-12));
  CHECK(r.f_att2.normalized().isApprox(Vec3::UnitY(), 1e-12));  // (4.9)
  // The spot moved a little: F_att1 pulls it back to the lock (4.8).
  robot.p_e1 += Vec3{0, 0.01, 0};
  r = g.update(Vec3{1.0, 0.1, 0.5}, robot, true, 1e-3);
  CHECK(r.f_att1.normalized().isApprox(-Vec3::UnitY(), 1e-12));
  // Release: position control again, re-seated on the spot, then (4.5) literally (decay 0).
  r = g.update(Vec3{1.0, 0.1, 0.5}, robot, false, 1e-3);
  CHECK_FALSE(r.orientation_mode);
  r = g.update(Vec3{1.0, 0.1, 0.5}, robot, false, 1e-3);
  CHECK(r.f_h_world.isApprox(40.0 * (robot.p_e1 - Vec3{1.0, 0.1, 0.5}), 1e-12));
}

TEST_CASE("haptic: mode switch offset decays with its time constant", "[haptic][force]") {
  ThreeDofParams p;
  p.offset_decay_s = 0.5;
  ThreeDofForceGenerator g(p);
  const ThreeDofRobot robot{Vec3{0, 0, 0}, Vec3{0, 0, 0.3}};
  (void)g.update(Vec3::Zero(), robot, true, 1e-3);
  (void)g.update(Vec3{0.1, 0, 0}, robot, false, 1e-3);  // release with the cursor 0.1 m off the spot
  for (int i = 1; i < 500; ++i) (void)g.update(Vec3{0.1, 0, 0}, robot, false, 1e-3);
  // 500 ticks of e^{−dt/τ}: 0.1·e^{−1}... the offset is −0.1 m along x at release
  CHECK(g.offset().x() == Approx(-0.1 * std::exp(-500e-3 / 0.5)).epsilon(1e-9));
}

TEST_CASE("haptic: a mode switch carries the felt spring force over and fades it with offset_decay_s", "[haptic][force]") {
  ThreeDofParams p;
  p.k_vir_N_per_m = 40.0;
  p.offset_decay_s = 0.5;
  ThreeDofForceGenerator g(p);
  const ThreeDofRobot robot{Vec3{0, 0, 0}, Vec3{0, 0, -0.3}};
  (void)g.update(Vec3::Zero(), robot, false, 1e-3);
  (void)g.update(Vec3::Zero(), robot, true, 1e-3);  // press: the cursor takes p_e2 from where it is
  // The cursor 0.05 m on: the operator feels F_h = 40·(p_e2 − target2) = (−2, 0, 0) N (4.10).
  ThreeDofResult r = g.update(Vec3{0.05, 0, 0}, robot, true, 1e-3);
  REQUIRE(r.f_h_world.isApprox(Vec3{-2.0, 0, 0}, 1e-12));
  // Release: (4.5)'s spring is re-seated on the spot (≈ zero), the −2 N felt is carried over, unchanged.
  r = g.update(Vec3{0.05, 0, 0}, robot, false, 1e-3);
  CHECK_FALSE(r.orientation_mode);
  CHECK(r.f_h_world.isApprox(Vec3{-2.0, 0, 0}, 1e-12));
  // The carry fades as the re-seat offset does, so with the robot and the grip still the felt force
  // stays −2 N while it passes from the carry to (4.5) of the cursor's 0.05 m: 40·(p_e1 − cursor − offset).
  for (int i = 0; i < 500; ++i) r = g.update(Vec3{0.05, 0, 0}, robot, false, 1e-3);
  CHECK(r.f_h_world.isApprox(Vec3{-2.0, 0, 0}, 1e-9));
  CHECK(g.offset().x() == Approx(-0.05 * std::exp(-501e-3 / 0.5)).epsilon(1e-9));
}

TEST_CASE("haptic: (4.16) torsion spring: k·angle about n_a × n_e", "[haptic][force]") {
  const Vec3 n_a = Vec3::UnitZ();
  const Vec3 n_e = Vec3{std::sin(0.3), 0, std::cos(0.3)};  // 0.3 rad toward +x
  const Vec3 s = torsion_moment(n_a, n_e, 2.0);
  CHECK(s.isApprox(Vec3{0, 0.6, 0}, 1e-12));  // z × x-ish = +y, 2·0.3
  CHECK(torsion_moment(n_a, n_a, 2.0).isZero(0.0));
  // Beyond 90° the angle is still right (asin would fold it back)
  const Vec3 n_far = Vec3{std::sin(2.0), 0, std::cos(2.0)};
  CHECK(torsion_moment(n_a, n_far, 1.0).norm() == Approx(2.0));
}

TEST_CASE("haptic: (4.17)–(4.21) 6-DOF three control points, three springs and their moments", "[haptic][force]") {
  SixDofParams p;
  p.k_vir_N_per_m = 10.0;
  p.stream_length_m = 0.3;
  SixDofRobot e;
  e.R_e = Mat3::Identity();  // n_e = z
  e.p_e1 = Vec3{0, 0, 0};
  e.p_e2 = Vec3{0, 0, -0.3};
  e.p_e3 = Vec3{0.1, 0, -0.3};
  // Stylus at the same place and orientation: every spring relaxed.
  SixDofCursor c{Vec3::Zero(), Mat3::Identity()};
  SixDofResult r = six_dof_forces(c, e, p);
  CHECK(r.targets[1].isApprox(Vec3{0, 0, -0.3}));  // (4.17)
  CHECK(r.targets[2].isApprox(e.p_e3));            // (4.18)
  CHECK(r.force_world.isZero(1e-12));
  CHECK(r.moment_world.isZero(1e-12));
  // Translate the stylus by +0.1 x: three equal springs −1 N x each. Moved to the tip, the two
  // springs below it add (0,0,−0.3)×(−1,0,0) + (0.1,0,−0.3)×(−1,0,0) = (0,0.3,0) + (0,0.3,0).
  c.p_a1 = Vec3{0.1, 0, 0};
  r = six_dof_forces(c, e, p);
  CHECK(r.force_world.isApprox(Vec3{-3.0, 0, 0}, 1e-12));
  CHECK(r.moment_world.isApprox(Vec3{0, 0.6, 0}, 1e-12));
  // Rotate the stylus 90° about z: n_a unchanged, p_a3 swings from +x to +y.
  c.p_a1 = Vec3::Zero();
  c.R_a = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  r = six_dof_forces(c, e, p);
  CHECK(r.targets[2].isApprox(Vec3{0, 0.1, -0.3}, 1e-12));
  const Vec3 f3 = 10.0 * (e.p_e3 - r.targets[2]);  // (1, −1, 0)
  CHECK(r.f_h[2].isApprox(f3, 1e-12));
  CHECK(r.force_world.isApprox(f3, 1e-12));
  // σ_h3 = (p_a3 − p_a1) × f_h3 = (0, 0.1, −0.3) × (1, −1, 0) = (−0.3, −0.3, −0.1)
  CHECK(r.moment_world.isApprox(Vec3{-0.3, -0.3, -0.1}, 1e-12));
  CHECK(r.misalignment_rad == Approx(0.0).margin(1e-12));
  // Attractive forces point from the robot points to the control points (4.19)
  CHECK(r.f_att[2].normalized().isApprox((r.targets[2] - e.p_e3).normalized(), 1e-12));
}

TEST_CASE("haptic: device-frame output: rotated by R_cᵀ, moments of 3-DOF-force devices reported", "[haptic][force]") {
  const Mat3 R = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();  // device x = world y
  const Vec3 f{0, 2.0, 0};
  const Vec3 m{0, 0, 0.5};
  const DeviceWrench w6 = to_device(f, m, R, DeviceKind::SixDofForce6);
  CHECK(w6.force.isApprox(Vec3{2.0, 0, 0}, 1e-12));
  CHECK(w6.moment.isApprox(Vec3{0, 0, 0.5}, 1e-12));
  CHECK_FALSE(w6.moment_dropped);
  const DeviceWrench w3 = to_device(f, m, R, DeviceKind::SixDofForce3);
  CHECK(w3.moment.isZero(0.0));
  CHECK(w3.moment_dropped);
  CHECK(w3.unrendered_moment.isApprox(Vec3{0, 0, 0.5}, 1e-12));
  const DeviceWrench w0 = to_device(f, Vec3::Zero(), R, DeviceKind::ThreeDof);
  CHECK_FALSE(w0.moment_dropped);
}

TEST_CASE("haptic: (4.7) is (3.28): one implementation and one default parameter set with the field code",
          "[haptic][force][issue17]") {
  // The haptic loop's attractive force is field::attractive_force bit for bit, and its defaults are the
  // controller's (K_att 5 N, K_s 200 /m, ε0 1e-4; before issue #17: 20 N and 400 /m).
  const AttractiveParams h{};
  const field::AttractiveParams f{};
  CHECK(h.k_att_N == f.k_att1);
  CHECK(h.k_s_per_m == f.k_s);
  CHECK(h.eps0 == f.epsilon0);
  CHECK(h.k_att_N == 5.0);
  CHECK(h.k_s_per_m == 200.0);
  for (double d : {0.0, 1e-4, 0.01, 0.023, 0.046, 0.069, 0.2, 1.0}) {
    const Vec3 p{0.3, -0.2, 1.0}, t = p + d * Vec3(0.6, 0.0, 0.8);
    const Vec3 a = attractive_force(p, t, h), b = field::attractive_force(p, t, f);
    CHECK(a.x() == b.x());
    CHECK(a.y() == b.y());
    CHECK(a.z() == b.z());
    CHECK(attractive_magnitude(d, h) == field::attractive_magnitude(d, f.k_att1, f.k_s, f.epsilon0));
  }
  // Half of K_att at ln(1/ε0)/K_s = 46.05 mm.
  CHECK(attractive_magnitude(std::log(1e4) / 200.0, h) == Approx(2.5).epsilon(1e-12));
}
