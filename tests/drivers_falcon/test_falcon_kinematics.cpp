// Delta kinematics of the Falcon: encoder scale, closed-form IK checked against the leg geometry
// rebuilt from its angles, IK→FK round trip over the workspace grid, our Jacobian against finite
// differences (and the published one's third-column error), torque ↔ motor command.
#include <catch2/catch.hpp>

#include <cmath>

#include "vf2/hal/falcon_kinematics.hpp"

using namespace vf2;
using namespace vf2::hal::falcon;

namespace {
// The workspace grid: the verified cube around the device origin, 9 points per axis (10 mm).
template <typename F>
void for_each_grid_point(int n, F&& f) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double h = kWorkspaceHalfSide;
        const Vec3 p_dev(-h + 2 * h * i / (n - 1), -h + 2 * h * j / (n - 1), -h + 2 * h * k / (n - 1));
        f(device_to_kinematic(p_dev));
      }
}
}  // namespace

TEST_CASE("Encoder counts map to arm angle by the drum ratio", "[falcon][kinematics]") {
  // One motor revolution (1280 counts) turns the arm by 360°·0.01425/0.110 = 46.636…°.
  REQUIRE(encoder_to_angle(0) == Approx(35.0 * kDegToRad).epsilon(1e-15));
  REQUIRE(encoder_to_angle(1280) == Approx((35.0 + 360.0 * 0.01425 / 0.110) * kDegToRad).epsilon(1e-14));
  REQUIRE(encoder_to_angle(-1280) == Approx((35.0 - 46.636363636363636) * kDegToRad).epsilon(1e-12));
  REQUIRE(kArmDegPerCount == Approx(0.036434659090909).epsilon(1e-12));
  std::int16_t c = 0;
  REQUIRE(angle_to_encoder(encoder_to_angle(-516), c) == KinStatus::Ok);
  REQUIRE(c == -516);
  REQUIRE(angle_to_encoder(encoder_to_angle(32767) + 0.01, c) == KinStatus::OutOfRange);
  REQUIRE(angle_to_encoder(std::nan(""), c) == KinStatus::NonFinite);
}

TEST_CASE("IK angles rebuild the commanded point through each leg's geometry", "[falcon][kinematics]") {
  const DeltaGeometry& g = kFalconGeometry;
  for_each_grid_point(5, [&](const Vec3& p) {
    Vec3 th;
    std::array<LegAngles, 3> legs{};
    REQUIRE(inverse_kinematics(p, th, &legs) == KinStatus::Ok);
    for (std::size_t i = 0; i < 3; ++i) {
      // Forward through the leg: p_leg = (a cos θ1 + L cos θ2 − c, b cos θ3 − f, a sin θ1 + L sin θ2),
      // then back to the base frame: p = Rz(φ)(p_leg + (r, s, 0)).
      const LegAngles& l = legs[i];
      const double L = g.d + g.e + g.b * std::sin(l.theta3);
      const Vec3 leg(g.a * std::cos(l.theta1) + L * std::cos(l.theta2) - g.c, g.b * std::cos(l.theta3) - g.f,
                     g.a * std::sin(l.theta1) + L * std::sin(l.theta2));
      const Vec3 rebuilt = Eigen::AngleAxisd(g.phi[i], Vec3::UnitZ()) * (leg + Vec3(g.r, g.s, 0.0));
      INFO("leg " << i << " at " << p.transpose());
      REQUIRE((rebuilt - p).norm() < 1e-12);
      REQUIRE(th[static_cast<Eigen::Index>(i)] == l.theta1);
    }
  });
}

TEST_CASE("IK is symmetric on the z axis and monotonic along it", "[falcon][kinematics]") {
  Vec3 lo, hi;
  REQUIRE(inverse_kinematics(device_to_kinematic(Vec3(0, 0, -0.02)), lo) == KinStatus::Ok);
  REQUIRE(inverse_kinematics(device_to_kinematic(Vec3(0, 0, 0.02)), hi) == KinStatus::Ok);
  // The three legs are 120° apart, so a point on the axis gives three equal arm angles
  // only if s and f rotate with the legs — they do (they are leg-frame offsets).
  REQUIRE(lo[0] == Approx(lo[1]).margin(1e-12));
  REQUIRE(lo[1] == Approx(lo[2]).margin(1e-12));
  REQUIRE(hi[0] > lo[0]);  // pulling the grip toward the operator raises every arm angle
}

TEST_CASE("IK rejects unreachable and non-finite points", "[falcon][kinematics]") {
  Vec3 th;
  REQUIRE(inverse_kinematics(Vec3(0, 0, 0.40), th) == KinStatus::Unreachable);
  REQUIRE(inverse_kinematics(Vec3(0.3, 0, 0.1), th) == KinStatus::Unreachable);
  REQUIRE(inverse_kinematics(Vec3(0, std::nan(""), 0.1), th) == KinStatus::NonFinite);
}

TEST_CASE("IK → FK round trip within 0.01 mm over the whole workspace grid", "[falcon][kinematics]") {
  double worst = 0.0;
  int max_iter = 0;
  Vec3 seed = kDeviceOriginInKinematic;
  for_each_grid_point(9, [&](const Vec3& p) {
    Vec3 th;
    REQUIRE(inverse_kinematics(p, th) == KinStatus::Ok);
    Vec3 back;
    // Seeded from the previous grid point (10 mm away, or a row/plane jump): as in the driver.
    const FkResult r = forward_kinematics(th, seed, back);
    INFO("p = " << p.transpose());
    REQUIRE(r.status == KinStatus::Ok);
    worst = std::max(worst, (back - p).norm());
    max_iter = std::max(max_iter, r.iterations);
    seed = back;
  });
  INFO("worst " << worst << " m, iterations ≤ " << max_iter);
  REQUIRE(worst < 1e-5);  // the requirement: 0.01 mm
  REQUIRE(worst < 1e-9);  // what Newton actually achieves
}

TEST_CASE("FK converges from the device origin to the cube's corners", "[falcon][kinematics]") {
  const double h = kWorkspaceHalfSide;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p = device_to_kinematic(Vec3((corner & 1) ? h : -h, (corner & 2) ? h : -h, (corner & 4) ? h : -h));
    Vec3 th, back;
    REQUIRE(inverse_kinematics(p, th) == KinStatus::Ok);
    const FkResult r = forward_kinematics(th, kDeviceOriginInKinematic, back);
    REQUIRE(r.status == KinStatus::Ok);
    REQUIRE((back - p).norm() < 1e-9);
  }
  Vec3 out = Vec3::Constant(7.0);
  // Angles no position produces (every arm straight up) do not converge, and leave out alone.
  REQUIRE(forward_kinematics(Vec3::Constant(3.0), kDeviceOriginInKinematic, out).status != KinStatus::Ok);
  REQUIRE(out == Vec3::Constant(7.0));
}

TEST_CASE("Derived Jacobians match central finite differences", "[falcon][kinematics]") {
  const double step = 1e-6;
  for_each_grid_point(5, [&](const Vec3& p) {
    Mat3 dth_dp, dp_dth;
    REQUIRE(angle_jacobian(p, dth_dp) == KinStatus::Ok);
    REQUIRE(jacobian(p, dp_dth) == KinStatus::Ok);
    Vec3 th0;
    REQUIRE(inverse_kinematics(p, th0) == KinStatus::Ok);
    for (int col = 0; col < 3; ++col) {
      // ∂θ/∂p_col from the IK.
      Vec3 tp, tm;
      REQUIRE(inverse_kinematics(p + step * Vec3::Unit(col), tp) == KinStatus::Ok);
      REQUIRE(inverse_kinematics(p - step * Vec3::Unit(col), tm) == KinStatus::Ok);
      const Vec3 fd = (tp - tm) / (2 * step);
      INFO("p " << p.transpose() << " column " << col << " fd " << fd.transpose() << " J "
                << dth_dp.col(col).transpose());
      REQUIRE((fd - dth_dp.col(col)).norm() < 1e-6 * std::max(1.0, fd.norm()));
      // ∂p/∂θ_col from the FK.
      Vec3 pp, pm;
      REQUIRE(forward_kinematics(th0 + step * Vec3::Unit(col), p, pp).status == KinStatus::Ok);
      REQUIRE(forward_kinematics(th0 - step * Vec3::Unit(col), p, pm).status == KinStatus::Ok);
      const Vec3 fd2 = (pp - pm) / (2 * step);
      REQUIRE((fd2 - dp_dth.col(col)).norm() < 1e-6 * std::max(1.0, fd2.norm()));
    }
  });
}

TEST_CASE("The published Jacobian's third column (sin θ2·sin θ2) disagrees with finite differences",
          "[falcon][kinematics]") {
  // Our z column is −sin θ2·sin θ3 / (a sin θ3 sin(θ1−θ2)); the published form uses sin θ2·sin θ2.
  // At a generic point the two differ, and only ours matches the finite difference.
  const Vec3 p = device_to_kinematic(Vec3(0.01, -0.015, 0.02));
  std::array<LegAngles, 3> legs{};
  Vec3 th;
  REQUIRE(inverse_kinematics(p, th, &legs) == KinStatus::Ok);
  Mat3 ours;
  REQUIRE(angle_jacobian(p, ours) == KinStatus::Ok);
  const double step = 1e-6;
  Vec3 tp, tm;
  REQUIRE(inverse_kinematics(p + step * Vec3::UnitZ(), tp) == KinStatus::Ok);
  REQUIRE(inverse_kinematics(p - step * Vec3::UnitZ(), tm) == KinStatus::Ok);
  const Vec3 fd = (tp - tm) / (2 * step);
  Vec3 published;
  for (std::size_t i = 0; i < 3; ++i) {
    const LegAngles& l = legs[i];
    const double den = kFalconGeometry.a * std::sin(l.theta3) * std::sin(l.theta1 - l.theta2);
    published[static_cast<Eigen::Index>(i)] = -std::sin(l.theta2) * std::sin(l.theta2) / den;
  }
  REQUIRE((ours.col(2) - fd).norm() < 1e-6);
  REQUIRE((published - fd).norm() > 1e-2);
}

TEST_CASE("Force → joint torque → force is the identity (virtual work)", "[falcon][kinematics]") {
  for_each_grid_point(3, [&](const Vec3& p) {
    const Vec3 f(1.5, -2.0, 4.0);
    Vec3 tau, back;
    REQUIRE(force_to_joint_torque(p, f, tau) == KinStatus::Ok);
    REQUIRE(joint_torque_to_force(p, tau, back) == KinStatus::Ok);
    REQUIRE((back - f).norm() < 1e-9);
    // Power balance for an arbitrary motion: F·ṗ = τ·θ̇ with ṗ = J θ̇.
    Mat3 J;
    REQUIRE(jacobian(p, J) == KinStatus::Ok);
    const Vec3 thdot(0.3, -0.1, 0.2);
    REQUIRE(f.dot(J * thdot) == Approx(tau.dot(thdot)).epsilon(1e-12));
  });
}

TEST_CASE("Torque → motor command: ×10000 with the firmware sign, clamped to int16 keeping direction",
          "[falcon][kinematics]") {
  bool sat = true;
  auto c = torque_to_motor_commands(Vec3(0.1, -0.25, 0.00004), &sat);
  REQUIRE_FALSE(sat);
  REQUIRE(c == std::array<std::int16_t, 3>{-1000, 2500, 0});  // 0.4 rounds to 0
  REQUIRE((motor_commands_to_torque(c) - Vec3(0.1, -0.25, 0.0)).norm() < 1e-15);
  // 6.5535 N·m would be 65535 counts: all three are scaled by 32767/65535 (direction kept).
  c = torque_to_motor_commands(Vec3(6.5535, -3.27675, 1.0), &sat);
  REQUIRE(sat);
  REQUIRE(c[0] == -32767);
  REQUIRE(c[1] == 16384);  // 32767.5·0.5 = 16383.75 → 16384
  REQUIRE(c[2] == -5000);
  c = torque_to_motor_commands(Vec3(std::nan(""), 0, 0), &sat);
  REQUIRE(c == std::array<std::int16_t, 3>{0, 0, 0});
}
