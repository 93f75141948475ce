// The composed haptic tick (haptic_loop.hpp): frames, faults, recovery, moments of 3-DOF-force devices.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "vf2/core/haptic/haptic_loop.hpp"
#include "vf2/core/haptic/random.hpp"

using namespace vf2;
using namespace vf2::haptic;

namespace {
constexpr double kDt = 1e-3;
HapticLoopParams still_mapping(DeviceKind kind) {
  HapticLoopParams p;
  p.device = kind;
  p.workspace.scaling_enabled = p.workspace.drifting_enabled = p.workspace.edge_motion_enabled = false;
  p.workspace.k_sc_initial = 25.0;
  p.workspace.yaw_rad = kPi / 2;  // device x = world y
  p.hfsc.enabled = false;
  p.limits.max_rate_N_per_s = 1e6;  // no rate limiting unless a test wants it
  return p;
}
}  // namespace

TEST_CASE("haptic: loop: spring force of (4.5) reaches the device in its own frame", "[haptic][loop]") {
  HapticLoop loop(still_mapping(DeviceKind::ThreeDof));
  loop.place_cursor(Vec3{1.0, 0.0, 0.5});
  DeviceSample s;  // grip at the centre
  RobotFeedback r;
  r.p_e1 = Vec3{1.0, 0.05, 0.5};  // robot 50 mm along world +y from the cursor
  r.p_e2 = r.p_e1 - Vec3{0.3, 0, 0};
  HapticLoopOutput o = loop.step(s, r, kDt);
  CHECK(o.fault == ForceFault::Recovering);  // first sample: nothing rendered
  CHECK(o.wrench.force.isZero(0.0));
  o = loop.step(s, r, kDt);
  REQUIRE(o.fault == ForceFault::None);
  CHECK(o.mapping.cursor_world.isApprox(Vec3{1.0, 0.0, 0.5}, 1e-12));
  // F_h = 40·(0, 0.05, 0) = 2 N along world +y = device +x
  CHECK(o.spring_force_device.isApprox(Vec3{2.0, 0, 0}, 1e-9));
  CHECK(o.wrench.force.isApprox(Vec3{2.0, 0, 0}, 1e-9));
  CHECK(o.target_count == 1);
  CHECK(o.targets[0].isApprox(o.mapping.cursor_world));
  CHECK(o.f_att[0].normalized().isApprox(-Vec3::UnitY(), 1e-9));  // robot pulled toward the cursor
}

TEST_CASE("haptic: loop: a NaN grip, a NaN robot state or a jump → zero force, fault, targets held", "[haptic][loop]") {
  HapticLoop loop(still_mapping(DeviceKind::ThreeDof));
  loop.place_cursor(Vec3{1.0, 0.0, 0.5});
  DeviceSample s;
  RobotFeedback r;
  r.p_e1 = Vec3{1.0, 0.05, 0.5};
  (void)loop.step(s, r, kDt);
  const HapticLoopOutput good = loop.step(s, r, kDt);
  REQUIRE(good.wrench.force.norm() > 1.0);

  DeviceSample bad = s;
  bad.position.y() = std::nan("");
  HapticLoopOutput o = loop.step(bad, r, kDt);
  CHECK(o.fault == ForceFault::NonFiniteInput);
  CHECK(o.status == Status::NonFiniteInput);
  CHECK(o.wrench.force.isZero(0.0));
  CHECK(o.targets[0] == good.targets[0]);
  CHECK(o.mapping.cursor_world == good.mapping.cursor_world);

  (void)loop.step(s, r, kDt);  // re-seat
  RobotFeedback bad_robot = r;
  bad_robot.v_e1.x() = std::numeric_limits<double>::infinity();
  o = loop.step(s, bad_robot, kDt);
  CHECK(o.fault == ForceFault::NonFiniteInput);
  CHECK(o.wrench.force.isZero(0.0));

  (void)loop.step(s, r, kDt);  // re-seat
  (void)loop.step(s, r, kDt);
  DeviceSample jump = s;
  jump.position.x() += 0.02;  // 20 mm in 1 ms
  o = loop.step(jump, r, kDt);
  CHECK(o.fault == ForceFault::PositionJump);
  CHECK(o.wrench.force.isZero(0.0));
}

TEST_CASE("haptic: loop: after a fault the force ramps back at the rate limit", "[haptic][loop]") {
  HapticLoopParams p = still_mapping(DeviceKind::ThreeDof);
  p.limits.max_rate_N_per_s = 200.0;
  HapticLoop loop(p);
  loop.place_cursor(Vec3::Zero());
  DeviceSample s;
  RobotFeedback r;
  r.p_e1 = Vec3{0.0, 0.1, 0.0};  // 4 N spring
  for (int i = 0; i < 100; ++i) (void)loop.step(s, r, kDt);
  DeviceSample bad = s;
  bad.position.x() = std::nan("");
  (void)loop.step(bad, r, kDt);
  CHECK(loop.step(s, r, kDt).fault == ForceFault::Recovering);
  double last = 0.0;
  for (int i = 0; i < 30; ++i) {
    const double f = loop.step(s, r, kDt).wrench.force.norm();
    CHECK(f - last <= 200.0 * kDt + 1e-12);
    last = f;
  }
  CHECK(last == Approx(4.0));
}

TEST_CASE("haptic: loop: 6-DOF with 3-DOF force reports the moment it cannot render", "[haptic][loop]") {
  for (DeviceKind kind : {DeviceKind::SixDofForce3, DeviceKind::SixDofForce6}) {
    HapticLoop loop(still_mapping(kind));
    loop.place_cursor(Vec3{1.0, 0.0, 0.5});
    DeviceSample s;
    s.orientation = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();  // stylus tilted
    RobotFeedback r;
    r.p_e1 = Vec3{1.0, 0.0, 0.5};
    r.p_e2 = r.p_e1 - Vec3{0, 0, 0.3};
    r.p_e3 = r.p_e2 + Vec3{0.1, 0, 0};
    (void)loop.step(s, r, kDt);
    const HapticLoopOutput o = loop.step(s, r, kDt);
    REQUIRE(o.fault == ForceFault::None);
    CHECK(o.target_count == 3);
    if (kind == DeviceKind::SixDofForce3) {
      CHECK(o.wrench.moment_dropped);
      CHECK(o.wrench.moment.isZero(0.0));
      CHECK(o.wrench.unrendered_moment.norm() > 0.01);
    } else {
      CHECK_FALSE(o.wrench.moment_dropped);
      CHECK(o.wrench.moment.norm() > 0.01);
    }
  }
}

TEST_CASE("haptic: loop: grip button switches the 3-DOF device to orientation control", "[haptic][loop]") {
  HapticLoop loop(still_mapping(DeviceKind::ThreeDof));
  loop.place_cursor(Vec3{1.0, 0.0, 0.5});
  DeviceSample s;
  RobotFeedback r;
  r.p_e1 = Vec3{1.0, 0.0, 0.5};
  r.p_e2 = Vec3{0.7, 0.0, 0.5};
  (void)loop.step(s, r, kDt);
  s.grip_button = true;
  const HapticLoopOutput o = loop.step(s, r, kDt);
  CHECK(o.orientation_mode);
  CHECK(o.target_count == 2);
  CHECK(o.targets[0].isApprox(r.p_e1));  // blast spot locked
  CHECK(o.targets[1].isApprox(r.p_e2));  // second point taken from where it is
}

TEST_CASE("haptic: loop: re-entering after the grip moved unobserved is no position jump", "[haptic][loop][bounds]") {
  // Outside Teleop the controller calls place_cursor() every tick and does not step the loop. The grip
  // moves 20 mm meanwhile (more than the 3 m/s·1 ms + 2 mm = 5 mm the guard allows per tick). The first
  // step afterwards must not report PositionJump: the guard's reference is re-seated with the cursor.
  HapticLoopParams p = still_mapping(DeviceKind::ThreeDof);
  p.limits.max_rate_N_per_s = 300.0;
  HapticLoop loop(p);
  loop.place_cursor(Vec3{1.0, 0.0, 0.5});
  DeviceSample s;
  RobotFeedback r;
  r.p_e1 = Vec3{1.0, 0.05, 0.5};
  r.p_e2 = r.p_e1 - Vec3{0.3, 0, 0};
  (void)loop.step(s, r, kDt);
  for (int i = 0; i < 100; ++i) REQUIRE(loop.step(s, r, kDt).fault == ForceFault::None);
  REQUIRE(loop.step(s, r, kDt).wrench.force.norm() == Approx(2.0));  // F_h = 40 N/m · 50 mm, ramped up
  // Teleop ends: the cursor is kept on the spot; the grip travels 20 mm.
  const Vec3 spot{1.2, 0.1, 0.4};
  for (int i = 0; i < 50; ++i) loop.place_cursor(spot);
  s.position = Vec3{0.02, 0.0, 0.0};
  r.p_e1 = spot + Vec3{0.0, 0.05, 0.0};  // the spring asks for 2 N again
  const HapticLoopOutput o = loop.step(s, r, kDt);
  CHECK(o.fault == ForceFault::None);  // was PositionJump (20 mm > 5 mm against the stale reference)
  CHECK(o.status == Status::Ok);
  CHECK(o.mapping.cursor_world.isApprox(spot, 1e-12));
  // The force memory is re-seated too: outside Teleop nothing was rendered, so the force ramps up from
  // zero at 300 N/s (0.3 N this tick), not from the 2 N of the last Teleop tick.
  CHECK(o.spring_force_device.norm() == Approx(2.0));
  CHECK(o.wrench.force.norm() == Approx(300.0 * kDt));
  // The guard watches again from the new reference.
  s.position.x() += 0.0051 + 0.003;
  CHECK(loop.step(s, r, kDt).fault == ForceFault::PositionJump);
}

TEST_CASE("haptic: loop: a refused jump is not integrated by the mapping (no cursor jump, no fake speed)",
          "[haptic][loop][bounds]") {
  // A 10 mm grip step in one tick (10 m/s) is refused by the guard. The next tick from the new place is
  // accepted; the mapping must start there at rest: the cursor stays where it was held (not k_sc·10 mm =
  // 250 mm away), the origin moves by exactly −k_sc·R·Δgrip, the hand speed is zero, nothing drifts.
  HapticLoopParams p = still_mapping(DeviceKind::ThreeDof);
  p.workspace.scaling_enabled = p.workspace.drifting_enabled = true;  // (4.27), (4.28) live
  HapticLoop loop(p);
  loop.place_cursor(Vec3{1.0, 0.0, 0.5});
  DeviceSample s;
  RobotFeedback r;
  r.p_e1 = Vec3{1.0, 0.0, 0.5};
  r.p_e2 = r.p_e1 - Vec3{0.3, 0, 0};
  for (int i = 0; i < 100; ++i) (void)loop.step(s, r, kDt);
  const WorkspaceState before = loop.mapper().state();
  DeviceSample jump = s;
  jump.position = Vec3{0.010, 0.0, 0.0};
  HapticLoopOutput o = loop.step(jump, r, kDt);
  REQUIRE(o.fault == ForceFault::PositionJump);
  CHECK(o.mapping.cursor_world == before.cursor_world);
  o = loop.step(jump, r, kDt);  // the grip stays at the new place: accepted
  REQUIRE(o.fault == ForceFault::None);
  CHECK(o.mapping.cursor_world.isApprox(before.cursor_world, 1e-12));
  CHECK(o.mapping.hand_velocity.isZero(0.0));
  CHECK_FALSE(o.mapping.fast);
  CHECK(o.mapping.k_sc == before.k_sc);
  // yaw = 90°: device x = world y, so the origin moves by −25·(0, 10 mm, 0).
  CHECK((o.mapping.origin_world - before.origin_world).isApprox(Vec3{0.0, -0.25, 0.0}, 1e-9));
  for (int i = 0; i < 500; ++i) o = loop.step(jump, r, kDt);
  CHECK(o.mapping.cursor_world.isApprox(before.cursor_world, 1e-12));  // no drift, no growth afterwards
  CHECK(o.mapping.k_sc == before.k_sc);
}

TEST_CASE("haptic: loop: the mapping's hand-speed bound is the guard's device speed", "[haptic][loop][bounds]") {
  HapticLoopParams p = still_mapping(DeviceKind::ThreeDof);
  p.limits.max_device_speed_m_per_s = 1.5;
  p.workspace.max_hand_speed_m_per_s = 99.0;  // overridden: one physical bound, haptic.max_device_speed_m_per_s
  const HapticLoop loop(p);
  CHECK(loop.mapper().params().max_hand_speed_m_per_s == 1.5);
  CHECK(loop.params().workspace.max_hand_speed_m_per_s == 1.5);
}

TEST_CASE("haptic: loop: under random grip jumps the cursor steps at most what an accepted hand step allows",
          "[haptic][loop][bounds]") {
  // The adversarial "jerks": the grip jumps to a random point every 5–50 ticks, wanders slowly between.
  // Per tick the cursor may move by k_sc·(the step the guard accepts, ≤ v_max·dt + allowance) plus the
  // drift (≤ k_dp·k_sc·v_max·dt) and the edge motion (k_em·dt); a refused jump moves it not at all.
  HapticLoopParams p;
  p.hfsc.enabled = false;
  HapticLoop loop(p);
  loop.place_cursor(Vec3{1.0, 0.0, 0.5});
  Rng rng(7);
  DeviceSample s;
  RobotFeedback r;
  r.p_e1 = Vec3{1.0, 0.0, 0.5};
  r.p_e2 = r.p_e1 - Vec3{0.3, 0, 0};
  (void)loop.step(s, r, kDt);
  const double k_max = p.workspace.k_sc_max;
  const double bound = k_max * (p.limits.max_device_speed_m_per_s * kDt + p.limits.jump_allowance_m) +
                       (p.workspace.k_dp * k_max * p.limits.max_device_speed_m_per_s + p.workspace.k_em_m_per_s) * kDt;
  int next_jump = 10, jumps = 0, refused = 0;
  Vec3 last_cursor = loop.mapper().state().cursor_world;
  for (int i = 0; i < 20000; ++i) {
    if (--next_jump <= 0) {
      s.position = Vec3(rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04));
      next_jump = 5 + static_cast<int>(rng.uniform(0.0, 45.0));
      ++jumps;
    } else {
      s.position += Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 3e-4;
    }
    const HapticLoopOutput o = loop.step(s, r, kDt);
    if (o.fault == ForceFault::PositionJump) ++refused;
    const Vec3 c = loop.mapper().state().cursor_world;
    REQUIRE((c - last_cursor).norm() <= bound);
    last_cursor = c;
    r.p_e1 = c;  // the robot follows the cursor
    r.p_e2 = c - Vec3{0.3, 0, 0};
  }
  CHECK(jumps > 600);
  CHECK(refused >= jumps * 9 / 10);  // nearly every jump exceeds 5 mm
  CHECK(loop.mapper().state().cursor_world.allFinite());
}
