// Forward kinematics (3.1)-(3.6), Jacobian and force mapping (3.14)-(3.22) of the thesis model.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <array>
#include <cstdint>
#include <cstdio>
#include <utility>
#include <vector>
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
  require_near(fk[2].p, {0, 0, 0.475}, 1e-12);       // top of the J1 column
  require_near(fk[2].R.col(2), {1, 0, 0}, 1e-12);    // α2 = −90°: z2 points forward
  require_near(fk[3].p, {0.180, 0, 0.475}, 1e-12);   // the shoulder's 180 mm, forward
  require_near(fk[3].R.col(2), {-1, 0, 0}, 1e-12);   // α2 + α3 = 90°: frame 3 as printed
  require_near(fk[4].p, {0.180, 0.170, 0.475}, 1e-12);  // J2 axis, offset a4 = -170 mm along x3 = -y
  require_near(fk[5].p, {0.180, 0.170, 0.860}, 1e-12);  // upper arm vertical
  require_near(fk[6].p, {0.180, 0, 0.860}, 1e-12);
  require_near(fk[7].p, {0.180, 0, 0.960}, 1e-12);
  require_near(fk[9].p, {0.625, 0, 0.960}, 1e-12);   // forearm 116 + 329 mm along +x (J1 offset -90 deg)
  require_near(fk[10].p, {0.715, 0, 0.960}, 1e-12);  // flange
  require_near(fk[11].p, {0.807, 0, 0.960}, 1e-12);
  require_near(fk[12].p, {0.807, 0, 0.693}, 1e-12);
  const double s110 = std::sin(110 * d), c110 = std::cos(110 * d);
  require_near(fk[12].R.col(2), {s110, 0, -c110}, 1e-12);  // stream direction 20 deg above +x
  require_near(fk[13].p, Vec3(0.807, 0, 0.693) + 0.197 * Vec3(s110, 0, -c110), 1e-12);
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
    require_near(fk[13].p, {0.0, 0.99211945, 0.76037797}, 1e-6);  // (-y, x, z) of the zero pose's p13
  }
  SECTION("J2 = 30 deg tilts everything above the J2 axis about x4 = -y") {
    REQUIRE(forward_kinematics(m, joints_deg(0, 30, 0, 0, 0, 0, 100), fk) == Status::Ok);
    // p13 - p4 = (0.81211945, -0.170, 0.28537797) rotated by -30 deg about +y, added to p4 = (0.18, 0.17, 0.475):
    // x = 0.18 + 0.81211945 cos30 - 0.28537797 sin30, z = 0.475 + 0.81211945 sin30 + 0.28537797 cos30
    require_near(fk[13].p, {0.74062709, 0.0, 1.12820429}, 1e-6);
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
  REQUIRE(tau[1] == Approx(-(p.x() - 0.180) * 10.0).margin(1e-9));  // lever arm 0.992 − 0.180 = 0.812 m
  // J7: the stream direction's share of the force
  REQUIRE(tau[6] == Approx(fk[12].R.col(2).dot(f)).margin(1e-12));
  // A pure moment about world z at any point drives only the joints whose axis has a z part.
  Vec6 M;
  M << 0, 0, 1.0, 0, 0, 0;
  const JointVec tm = joint_torque(m, fk, 13, p, M);
  REQUIRE(tm[0] == Approx(1.0).margin(1e-12));
  REQUIRE(tm[6] == Approx(0.0).margin(1e-12));
}

// ---------------------------------------------------------------------------------------------------------
// The VM-6083's published geometry, as a technician checks it with a tape measure: distances between joint
// axes, independent of the joint zeros and signs (and of how the model's frames are laid). Each joint axis is
// recovered from the motion itself: turn joint j by a small angle, and the axis is the line of the rigid
// motion of the distal frames (its rotation axis and the points it leaves fixed).
namespace {
struct Line {
  Vec3 point;
  Vec3 dir;  // unit
};

Line joint_axis(const RobotModel& m, const JointVec& q, int joint) {
  FrameSet a, b;
  JointVec q2 = q;
  q2[joint] += 1e-3;
  REQUIRE(forward_kinematics(m, q, a) == Status::Ok);
  REQUIRE(forward_kinematics(m, q2, b) == Status::Ok);
  const int k = m.end_effector_frame;
  const Mat3 R = b[k].R * a[k].R.transpose();  // world-frame rotation of the motion
  const Vec3 t = b[k].p - R * a[k].p;           // x ↦ R x + t
  const Eigen::AngleAxisd aa(R);
  // Points c on the axis satisfy (I − R) c = t; the minimum-norm solution is the foot from the origin.
  const Vec3 c = (Mat3::Identity() - R).completeOrthogonalDecomposition().solve(t);
  return {c, aa.axis().normalized()};
}

// Closest points of two lines (not parallel): returns the foot on each.
std::pair<Vec3, Vec3> closest_points(const Line& l1, const Line& l2) {
  const Vec3 w = l1.point - l2.point;
  const double b = l1.dir.dot(l2.dir), dd = l1.dir.dot(w), e = l2.dir.dot(w);
  const double den = 1.0 - b * b;
  const double s = (b * e - dd) / den, t = (e - b * dd) / den;
  return {l1.point + s * l1.dir, l2.point + t * l2.dir};
}

double distance_parallel(const Line& l1, const Line& l2) { return (l2.point - l1.point).cross(l1.dir).norm(); }

double distance_to_line(const Vec3& p, const Line& l) { return (p - l.point).cross(l.dir).norm(); }

JointVec random_pose(const RobotModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVec q;
  for (int j = 0; j < kJoints; ++j) {
    const JointSpec& s = m.joints[static_cast<std::size_t>(j)];
    q[j] = s.min + (s.max - s.min) * u(rng);
  }
  return q;
}
}  // namespace

TEST_CASE("The model has the VM-6083's published geometry at every pose (tape-measure invariants)",
          "[kinematics][vm6083]") {
  // Published VM-6083 dimensions (core/README.md, "Reading Table 3.1"): J2 axis 475 mm above the base and
  // 180 mm in front of the J1 axis; upper arm (J2-J3) 385 mm; 100 mm offset at the elbow; 445 mm from the J3 axis
  // to the wrist centre along the forearm; 90 mm wrist centre to flange.
  const RobotModel m = thesis_vm6083_model();
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 21; ++trial) {
    const JointVec q = trial == 0 ? JointVec(joints_deg(0, 0, 0, 0, 0, 0, 100)) : random_pose(m, rng);
    INFO("trial " << trial << " q = " << q.transpose());
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    const Line j1 = joint_axis(m, q, 0), j2 = joint_axis(m, q, 1), j3 = joint_axis(m, q, 2);
    const Line j4 = joint_axis(m, q, 3), j5 = joint_axis(m, q, 4), j6 = joint_axis(m, q, 5);
    // J1 is the base's vertical; J2 crosses it at right angles, 475 mm up and 180 mm away.
    REQUIRE(std::abs(j1.dir.dot(Vec3::UnitZ())) == Approx(1.0).margin(1e-9));
    REQUIRE(std::abs(j1.dir.dot(j2.dir)) == Approx(0.0).margin(1e-9));
    const auto [on_j1, on_j2] = closest_points(j1, j2);
    CHECK(on_j1.z() == Approx(0.475).margin(1e-6));
    CHECK((on_j2 - on_j1).norm() == Approx(0.180).margin(1e-6));
    // J2 and J3 are parallel, 385 mm apart (the upper arm).
    REQUIRE(std::abs(j2.dir.dot(j3.dir)) == Approx(1.0).margin(1e-9));
    CHECK(distance_parallel(j2, j3) == Approx(0.385).margin(1e-6));
    // The wrist centre: where J4, J5 and J6 meet (a spherical wrist).
    const auto [on_j4, on_j5] = closest_points(j4, j5);
    CHECK((on_j4 - on_j5).norm() == Approx(0.0).margin(1e-6));
    const Vec3 wrist = on_j4;
    CHECK(distance_to_line(wrist, j6) == Approx(0.0).margin(1e-6));
    // J3 to the forearm (J4) axis: the 100 mm elbow offset, then 445 mm along the forearm to the wrist centre.
    REQUIRE(std::abs(j3.dir.dot(j4.dir)) == Approx(0.0).margin(1e-9));
    const auto [on_j3, foot_j4] = closest_points(j3, j4);
    CHECK((foot_j4 - on_j3).norm() == Approx(0.100).margin(1e-6));
    CHECK((wrist - foot_j4).norm() == Approx(0.445).margin(1e-6));
    // Wrist centre to the flange (frame 10), along J6.
    CHECK((fk[10].p - wrist).norm() == Approx(0.090).margin(1e-6));
    CHECK(distance_to_line(fk[10].p, j6) == Approx(0.0).margin(1e-6));
  }
}

TEST_CASE("The wrist centre reaches 1,021 mm from the J1 axis, the VM-6083's reach", "[kinematics][vm6083]") {
  // Hand-worked: 180 mm shoulder + 385 mm upper arm + √(100² + 445²) = 456.10 mm elbow-to-wrist when the upper arm
  // and the J3-wrist line are aligned: 1,021.10 mm. The joint limits allow the alignment; search J2 × J3 (the only
  // joints that change the wrist centre's distance from J1) on a 0.1° grid around it, then in 0.01° steps.
  const RobotModel m = thesis_vm6083_model();
  const double analytic = 0.180 + 0.385 + std::hypot(0.100, 0.445);
  auto radial = [&](double q2_deg, double q3_deg) {
    FrameSet fk;
    REQUIRE(forward_kinematics(m, joints_deg(0, q2_deg, q3_deg, 0, 0, 0, 100), fk) == Status::Ok);
    return std::hypot(fk[9].p.x(), fk[9].p.y());
  };
  double best = 0.0, b2 = 0.0, b3 = 0.0;
  for (double q2 = -100.0; q2 <= 100.0; q2 += 1.0)
    for (double q3 = -70.0; q3 <= 160.0; q3 += 1.0)
      if (const double r = radial(q2, q3); r > best) best = r, b2 = q2, b3 = q3;
  for (double q2 = b2 - 1.0; q2 <= b2 + 1.0; q2 += 0.01)
    for (double q3 = b3 - 1.0; q3 <= b3 + 1.0; q3 += 0.01) best = std::max(best, radial(q2, q3));
  CHECK(analytic == Approx(1.021098).margin(1e-6));
  CHECK(best <= analytic + 1e-9);
  CHECK(best == Approx(analytic).margin(1e-6));
}

TEST_CASE("Reach and workspace of the flange, the nozzle exit and the blasting spot (README's figures)",
          "[kinematics][vm6083][workspace]") {
  // Monte Carlo over the joint ranges (every joint uniform, the stream 100-500 mm): each point's largest distance
  // from the J1 axis, its height range, and the volume of the 50 mm voxels it reaches. The thesis (§4.3.2) quotes
  // for the manipulator "a workspace of approximately 4 m³, and a maximum reachable length of 1.6 m", and says it
  // is "approximately 1.6 m tall when fully extended" (§1). Bounds by hand: the wrist centre is at most
  // 1,021.1 mm from the J1 axis (the test above), the flange 90 mm further, the nozzle exit at most
  // 90 + 92 + 267 + 97 = 546 mm beyond the wrist centre, the spot 500 mm beyond that. Fully extended upwards the
  // flange stands 475 + 385 + 456.1 + 90 = 1,406 mm high; the straight chain bounds the spot's reach by 2,067 mm.
  const RobotModel m = thesis_vm6083_model();
  std::mt19937_64 rng(7);
  constexpr double voxel = 0.05;
  constexpr int kSamples = 400'000;
  struct Reach {
    const char* name = "";
    double reach = 0.0, top = -1e9, bottom = 1e9, volume = 0.0;
    std::vector<std::int64_t> keys;
  };
  std::array<Reach, 3> pts{};
  pts[0].name = "flange";
  pts[1].name = "nozzle exit";
  pts[2].name = "blasting spot";
  for (auto& r : pts) r.keys.reserve(kSamples);
  const auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / voxel)) + 1000; };
  for (int i = 0; i < kSamples; ++i) {
    const JointVec q = random_pose(m, rng);
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    const std::array<Vec3, 3> at{fk[10].p, fk[12].apply(Vec3(0, 0, 0.097)), fk[13].p};
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec3& p = at[k];
      pts[k].reach = std::max(pts[k].reach, std::hypot(p.x(), p.y()));
      pts[k].top = std::max(pts[k].top, p.z());
      pts[k].bottom = std::min(pts[k].bottom, p.z());
      pts[k].keys.push_back((cell(p.x()) * 2000 + cell(p.y())) * 2000 + cell(p.z()));
    }
  }
  for (auto& r : pts) {
    std::sort(r.keys.begin(), r.keys.end());
    const auto cells = static_cast<double>(std::unique(r.keys.begin(), r.keys.end()) - r.keys.begin());
    r.volume = cells * voxel * voxel * voxel;
    std::printf("workspace of the %s: reach %.3f m from the J1 axis, z %.3f to %.3f m, %.2f m^3 (50 mm voxels, "
                "%d random poses)\n",
                r.name, r.reach, r.bottom, r.top, r.volume, kSamples);
  }
  const Reach &flange = pts[0], &exit = pts[1], &spot = pts[2];
  CHECK(flange.reach <= 1.021098 + 0.090 + 1e-9);
  CHECK(flange.reach > 1.05);
  CHECK(flange.top <= 1.406098 + 1e-9);
  CHECK(flange.top > 1.35);
  CHECK(exit.reach <= 1.021098 + 0.546 + 1e-9);
  CHECK(spot.reach <= 1.021098 + 0.546 + 0.500 + 1e-9);
  CHECK(spot.reach > 1.6);  // the thesis: 1.6 m with the nozzle and the stream
  // The flange's region is about the thesis's 4 m³ (a 1.1 m sphere less what the base and limits exclude).
  CHECK(flange.volume > 2.5);
  CHECK(flange.volume < 4.0 / 3.0 * 3.14159265 * std::pow(1.111098, 3));
  CHECK(flange.volume < exit.volume);
  CHECK(exit.volume < spot.volume);
}

namespace {
// FK without the model's sin/cos cache: the product of frame_transform (every angle's std::cos/std::sin
// taken afresh), as (3.4) reads.
FrameSet fk_uncached(const RobotModel& m, const JointVec& q) {
  FrameSet out;
  out.frames[0] = m.base;
  for (int i = 1; i <= m.frame_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.frames[k] = out.frames[k - 1] * frame_transform(m.frames[k - 1], q);
  }
  out.count = m.frame_count;
  return out;
}

bool same_bits(const FrameSet& a, const FrameSet& b, int count) {
  for (int k = 0; k <= count; ++k)
    for (int r = 0; r < 3; ++r) {
      if (std::bit_cast<std::uint64_t>(a[k].p[r]) != std::bit_cast<std::uint64_t>(b[k].p[r])) return false;
      for (int c = 0; c < 3; ++c)
        if (std::bit_cast<std::uint64_t>(a[k].R(r, c)) != std::bit_cast<std::uint64_t>(b[k].R(r, c))) return false;
    }
  return true;
}
}  // namespace

TEST_CASE("FK with the constant angles' cached sin/cos has the bits of FK computed afresh", "[kinematics][3.4][cache]") {
  const RobotModel m = thesis_vm6083_model();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int n = 0; n < 2000; ++n) {
    JointVec q;
    for (int j = 0; j < kJoints; ++j) {
      const auto& js = m.joints[static_cast<std::size_t>(j)];
      q[j] = js.min + u(rng) * (js.max - js.min);
    }
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    REQUIRE(same_bits(fk, fk_uncached(m, q), m.frame_count));
    ++checked;
  }
  CHECK(checked == 2000);
}

TEST_CASE("FK's sin/cos cache is used, and a frame edited after index_joints is recomputed", "[kinematics][cache]") {
  RobotModel m = thesis_vm6083_model();
  const JointVec q = joints_deg(10, 20, 30, 40, 50, 60, 200);
  FrameSet ref;
  REQUIRE(forward_kinematics(m, q, ref) == Status::Ok);

  SECTION("a wrong cached value changes FK: the cache is the path taken (negative control)") {
    // Frame 3's α (180°) is constant: poison its cached cosine while its key still matches.
    m.trig[2].cos_alpha = 0.5;
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    CHECK_FALSE(same_bits(fk, ref, m.frame_count));
  }
  SECTION("editing α without index_joints: the key no longer matches, so FK recomputes") {
    m.frames[2].alpha = 170 * d;
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    CHECK(same_bits(fk, fk_uncached(m, q), m.frame_count));
    CHECK_FALSE(same_bits(fk, ref, m.frame_count));
  }
  SECTION("+0 and −0 are told apart (their sines differ in sign)") {
    m.frames[4].theta = -0.0;  // cached as +0 by index_joints
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    CHECK(same_bits(fk, fk_uncached(m, q), m.frame_count));
  }
  SECTION("a model never indexed (no cache) gives the same bits") {
    for (auto& t : m.trig) t.valid = false;
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    CHECK(same_bits(fk, ref, m.frame_count));
  }
}
