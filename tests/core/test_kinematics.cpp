// Forward kinematics (3.1)-(3.6), Jacobian and force mapping (3.14)-(3.22) of the thesis model.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "vf2/core/kinematics.hpp"

using namespace vf2;

namespace {
constexpr double d = kDegToRad;

JointVec joints_deg(double q1, double q2, double q3, double q4, double q5, double q6, double q7_mm) {
  JointVec q;
  q << q1 * d, q2 * d, q3 * d, q4 * d, q5 * d, q6 * d, q7_mm * kMmToM;
  return q;
}

void require_near(const Vec3& a, const Vec3& b, double tol) {
  INFO("got " << a.transpose() << " expected " << b.transpose());
  REQUIRE((a - b).norm() < tol);
}
}  // namespace

TEST_CASE("FK at the zero pose matches the hand-worked frame origins of Table 3.1", "[kinematics][3.1]") {
  const RobotModel m = thesis_vm6083_model();
  FrameSet fk;
  REQUIRE(forward_kinematics(m, joints_deg(0, 0, 0, 0, 0, 0, 100), fk) == Status::Ok);
  // Worked by hand in core/README.md ("Zero pose, by hand"), metres.
  require_near(fk[1].p, {0, 0, 0.290}, 1e-12);
  require_near(fk[3].p, {0, 0, 0.655}, 1e-12);
  require_near(fk[4].p, {0, 0.170, 0.655}, 1e-12);   // J2 axis, offset a4 = -170 mm along x3 = -y
  require_near(fk[5].p, {0, 0.170, 1.040}, 1e-12);   // upper arm vertical
  require_near(fk[6].p, {0, 0, 1.040}, 1e-12);
  require_near(fk[7].p, {0, 0, 1.140}, 1e-12);
  require_near(fk[9].p, {0.445, 0, 1.140}, 1e-12);   // forearm 116 + 329 mm along +x (J1 offset -90 deg)
  require_near(fk[10].p, {0.535, 0, 1.140}, 1e-12);  // flange
  require_near(fk[11].p, {0.627, 0, 1.140}, 1e-12);
  require_near(fk[12].p, {0.627, 0, 0.873}, 1e-12);
  const double s110 = std::sin(110 * d), c110 = std::cos(110 * d);
  require_near(fk[12].R.col(2), {s110, 0, -c110}, 1e-12);  // stream direction 20 deg above +x
  require_near(fk[13].p, Vec3(0.627, 0, 0.873) + 0.197 * Vec3(s110, 0, -c110), 1e-12);
  // (3.6): the stream length is ||p13 - p12|| - 97 mm (nozzle exit) = q7
  REQUIRE((fk[13].p - fk[12].p).norm() - 0.097 == Approx(0.100).margin(1e-12));
  // (3.26): n_e is the stream direction
  require_near(end_effector_direction(m, fk), fk[12].R.col(2), 1e-12);
}

TEST_CASE("FK at hand-worked poses", "[kinematics][3.4]") {
  const RobotModel m = thesis_vm6083_model();
  FrameSet fk;
  SECTION("J1 = 90 deg rotates the whole arm about the world z axis") {
    REQUIRE(forward_kinematics(m, joints_deg(90, 0, 0, 0, 0, 0, 100), fk) == Status::Ok);
    require_near(fk[13].p, {0.0, 0.81211944, 0.94037796}, 1e-6);  // (-y, x, z) of the zero pose's p13
  }
  SECTION("J2 = 30 deg tilts everything above the J2 axis about x4 = -y") {
    REQUIRE(forward_kinematics(m, joints_deg(0, 30, 0, 0, 0, 0, 100), fk) == Status::Ok);
    // p13 - p4 = (0.81211944, -0.170, 0.28537796) rotated by -30 deg about +y, added to p4 = (0, 0.17, 0.655):
    // x = 0.81211944 cos30 - 0.28537796 sin30, z = 0.655 + 0.81211944 sin30 + 0.28537796 cos30
    require_near(fk[13].p, {0.56062708, 0.0, 1.30820428}, 1e-6);
  }
  SECTION("J7 moves the blasting spot along the stream only") {
    FrameSet fk2;
    REQUIRE(forward_kinematics(m, joints_deg(10, 20, 30, 40, 50, 60, 100), fk) == Status::Ok);
    REQUIRE(forward_kinematics(m, joints_deg(10, 20, 30, 40, 50, 60, 500), fk2) == Status::Ok);
    require_near(fk2[13].p - fk[13].p, 0.4 * fk[12].R.col(2), 1e-12);
    require_near(fk2[12].p, fk[12].p, 1e-15);
  }
  SECTION("rotation matrices stay orthonormal") {
    REQUIRE(forward_kinematics(m, joints_deg(-120, 80, -60, 45, -85, 170, 300), fk) == Status::Ok);
    for (int k = 1; k <= 13; ++k) {
      REQUIRE((fk[k].R * fk[k].R.transpose() - Mat3::Identity()).norm() < 1e-12);
      REQUIRE(fk[k].R.determinant() == Approx(1.0).margin(1e-12));
    }
  }
}

TEST_CASE("A frame transform follows (3.2)-(3.3) literally", "[kinematics][3.2]") {
  FrameSpec f{0.3, -0.7, 0.25, 0.4, JointSlot::None, -1, 1.0};
  const Pose t = frame_transform(f, JointVec::Zero());
  const double ct = std::cos(0.3), st = std::sin(0.3), ca = std::cos(-0.7), sa = std::sin(-0.7);
  Mat3 R;
  R << ct, -ca * st, sa * st, st, ca * ct, -sa * ct, 0, sa, ca;
  REQUIRE((t.R - R).norm() < 1e-15);
  require_near(t.p, {0.25 * ct, 0.25 * st, 0.4}, 1e-15);
}

TEST_CASE("The base transform is applied in front of the chain", "[kinematics][base]") {
  RobotModel m = thesis_vm6083_model();
  FrameSet a, b;
  const JointVec q = joints_deg(10, 20, 30, 40, 50, 60, 200);
  REQUIRE(forward_kinematics(m, q, a) == Status::Ok);
  m.base.p = Vec3(1.5, -0.2, 0.3);
  m.base.R = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();
  REQUIRE(forward_kinematics(m, q, b) == Status::Ok);
  require_near(b[13].p, m.base.apply(a[13].p), 1e-12);
}

TEST_CASE("FK refuses non-finite joints and leaves the frames untouched", "[kinematics][safety]") {
  const RobotModel m = thesis_vm6083_model();
  FrameSet fk;
  REQUIRE(forward_kinematics(m, JointVec::Zero(), fk) == Status::Ok);
  const Vec3 before = fk[13].p;
  JointVec q = JointVec::Zero();
  q[3] = std::nan("");
  REQUIRE(forward_kinematics(m, q, fk) == Status::NonFiniteInput);
  q[3] = std::numeric_limits<double>::infinity();
  REQUIRE(forward_kinematics(m, q, fk) == Status::NonFiniteInput);
  REQUIRE(fk[13].p == before);
}

TEST_CASE("Jacobian equals central finite differences of FK on every link", "[kinematics][jacobian]") {
  // Tolerance: central differences with h = 1e-6 have truncation error O(h²·|p'''|) ≈ 1e-12 m and
  // rounding error O(ε·|p|/h) ≈ 2e-10; 1e-7 leaves a wide margin while catching any wrong column
  // (a wrong axis or lever arm errs by > 1e-2).
  const RobotModel m = thesis_vm6083_model();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    JointVec q;
    for (int j = 0; j < kJoints; ++j) {
      const JointSpec& s = m.joints[static_cast<std::size_t>(j)];
      q[j] = s.min + (s.max - s.min) * u(rng);
    }
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    for (int link = 1; link <= 13; ++link) {
      const Vec3 local(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      const Vec3 p = fk[link].apply(local);
      const Jacobian J = point_jacobian(m, fk, link, p);
      for (int j = 0; j < kJoints; ++j) {
        JointVec qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        FrameSet fp, fm;
        REQUIRE(forward_kinematics(m, qp, fp) == Status::Ok);
        REQUIRE(forward_kinematics(m, qm, fm) == Status::Ok);
        const Vec3 v_fd = (fp[link].apply(local) - fm[link].apply(local)) / (2 * h);
        // angular part: R' Rᵀ = [ω]x
        const Mat3 W = (fp[link].R - fm[link].R) / (2 * h) * fk[link].R.transpose();
        const Vec3 w_fd(W(2, 1), W(0, 2), W(1, 0));
        INFO("trial " << trial << " link " << link << " joint " << j + 1);
        REQUIRE((J.block<3, 1>(3, j) - v_fd).norm() < 1e-7);
        REQUIRE((J.block<3, 1>(0, j) - w_fd).norm() < 1e-7);
      }
    }
  }
}

TEST_CASE("H_i has exactly zero rows for joints that do not move link i (3.16)", "[kinematics][3.16]") {
  const RobotModel m = thesis_vm6083_model();
  FrameSet fk;
  REQUIRE(forward_kinematics(m, joints_deg(15, -25, 40, 10, 30, -50, 250), fk) == Status::Ok);
  // joint frames: J1→1, J2→4, J3→6, J4→8, J5→9, J6→10, J7→13
  const int joint_frame[kJoints] = {1, 4, 6, 8, 9, 10, 13};
  for (int link = 1; link <= 13; ++link) {
    const ForceMap H = force_map(m, fk, link, fk[link].apply(Vec3(0.01, 0.02, 0.03)));
    for (int j = 0; j < kJoints; ++j) {
      INFO("link " << link << " joint " << j + 1);
      if (joint_frame[j] > link) {
        REQUIRE(H.row(j).isZero(0.0));
      } else {
        REQUIRE(H.row(j).norm() > 0.0);
      }
    }
  }
}

TEST_CASE("Force mapping: a pure force at the blasting spot gives the virtual-work torques", "[kinematics][3.14]") {
  const RobotModel m = thesis_vm6083_model();
  FrameSet fk;
  REQUIRE(forward_kinematics(m, joints_deg(0, 0, 0, 0, 0, 0, 100), fk) == Status::Ok);
  const Vec3 p = fk[13].p;
  Vec6 F;
  F << 0, 0, 0, 0, 0, -10.0;  // 10 N downward at the spot
  const JointVec tau = joint_torque(m, fk, 13, p, F);
  // J1 axis is world z: a vertical force has no moment about it.
  REQUIRE(tau[0] == Approx(0.0).margin(1e-12));
  // J2 axis: x4 = (0,-1,0) through p4; τ = axis · ((p - p4) × F)
  const Vec3 f(0, 0, -10.0);
  const Vec3 axis2(0, -1, 0);
  REQUIRE(tau[1] == Approx(axis2.dot((p - fk[4].p).cross(f))).margin(1e-12));
  REQUIRE(tau[1] == Approx(-(p.x() - 0.0) * 10.0).margin(1e-9));  // lever arm x = 0.812 m
  // J7: the stream direction's share of the force
  REQUIRE(tau[6] == Approx(fk[12].R.col(2).dot(f)).margin(1e-12));
  // A pure moment about world z at any point drives only the joints whose axis has a z part.
  Vec6 M;
  M << 0, 0, 1.0, 0, 0, 0;
  const JointVec tm = joint_torque(m, fk, 13, p, M);
  REQUIRE(tm[0] == Approx(1.0).margin(1e-12));
  REQUIRE(tm[6] == Approx(0.0).margin(1e-12));
}
