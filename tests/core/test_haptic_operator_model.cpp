// Simulated operator: paths, determinism, XHM-driven scatter, and the lockstep HFSC experiment
// (Table 5.8's qualitative result: σ with HFSC below σ without at low and medium damping).
#include <catch2/catch.hpp>

#include <cmath>

#include "vf2/core/haptic/haptic_loop.hpp"
#include "vf2/core/haptic/human_factors.hpp"
#include "vf2/core/haptic/operator_model.hpp"

using namespace vf2;
using namespace vf2::haptic;

namespace {
constexpr double kDt = 1e-3;

// The wall of §5.4.2: a vertical plane x = 1.2 m in front of the robot, track centre at 0.6 m height.
OperatorModelParams circle_operator(double width, std::uint64_t seed) {
  OperatorModelParams p;
  p.seed = seed;
  p.path.kind = TaskPathKind::CircularTrack;
  p.path.width_m = width;
  p.xhm.G_x = 1.75;  // §5.4.2
  return p;
}

struct Run {
  double sigma = 0.0;       // (5.12) of the end-effector about r_b, m
  double speed = 0.0;       // mean end-effector speed, m/s
  double ip = 0.0;          // (5.4)
  double hfsc_fraction = 0.0;
};

// Lockstep: operator → device grip → HapticLoop → virtual end-effector (damped first-order plant)
// → back. The plant stands in for the virtual robot with joints 1–3 damped by β (§5.4.2):
// β_c·ṗ_e = F_att with β_c = β_joint / L² for an effective lever arm L = 1 m.
Run run_track(double beta_joint, bool hfsc, double width, std::uint64_t seed, double seconds) {
  HapticLoopParams hp;
  hp.device = DeviceKind::ThreeDof;
  hp.workspace.scaling_enabled = false;  // k_sc fixed at 25 as in §5.4.2
  hp.workspace.drifting_enabled = false;
  hp.workspace.edge_motion_enabled = false;
  hp.workspace.k_sc_initial = 25.0;
  hp.workspace.yaw_rad = kPi / 2;  // camera looks along +x at the wall: device x → world y
  hp.workspace.pitch_rad = kPi / 2;  // device y → world z (up), device z → world −x (toward the viewer)
  hp.three_dof.attractive = AttractiveParams{2.0, 500.0, 1e-4};
  hp.three_dof.k_vir_N_per_m = 40.0;
  hp.hfsc.enabled = hfsc;
  hp.hfsc.path_width_m = width;
  hp.hfsc.xhm.G_x = 1.75;
  HapticLoop loop(hp);

  OperatorModel op(circle_operator(width, seed));  // default operator: speed factor 2
  const Vec3 start = op.path_point(0.0);
  // Device grip at its centre, cursor placed on the start point, robot there too.
  loop.place_cursor(start);
  Vec3 p_e = start;
  Vec3 v_e = Vec3::Zero();
  const double beta_c = beta_joint / 1.0;

  CircularTrackSigma sig(op.params().path.radius_m);
  Vec3 force_device = Vec3::Zero();
  std::size_t hfsc_ticks = 0, counted = 0;
  const auto steps = static_cast<int>(seconds / kDt);
  for (int i = 0; i < steps; ++i) {
    OperatorInput oi;
    oi.felt_force_device = force_device;
    oi.R_world_from_device = loop.mapper().rotation();
    oi.origin_world = loop.mapper().state().origin_world;
    oi.k_sc = loop.mapper().state().k_sc;
    const OperatorOutput oo = op.step(oi, kDt);

    DeviceSample ds;
    ds.position = oo.grip_device;
    RobotFeedback rf;
    rf.p_e1 = p_e;
    rf.p_e2 = p_e - Vec3{0.3, 0, 0};
    rf.v_e1 = v_e;
    const HapticLoopOutput ho = loop.step(ds, rf, kDt);
    REQUIRE(ho.status == Status::Ok);
    force_device = ho.wrench.force;

    // Plant: damped end-effector driven by the attractive force toward its target.
    v_e = ho.f_att[0] / beta_c;
    p_e += v_e * kDt;

    if (i * kDt > 5.0) {  // after the start-up transient
      sig.add_point(p_e, op.params().path.centre_m, op.plane_normal(), v_e.norm(), width);
      ++counted;
      if (ho.hfsc.active) ++hfsc_ticks;
    }
  }
  Run r;
  r.sigma = sig.sigma();
  r.speed = sig.mean_speed();
  r.ip = index_of_performance(r.speed, width, r.sigma);
  r.hfsc_fraction = counted ? static_cast<double>(hfsc_ticks) / static_cast<double>(counted) : 0.0;
  return r;
}
}  // namespace

TEST_CASE("haptic: operator model: circular track geometry r = 375 mm, clockwise", "[haptic][operator]") {
  OperatorModel op(circle_operator(0.04, 1));
  CHECK(op.path_length() == Approx(2 * kPi * 0.375));
  const Vec3 c = op.params().path.centre_m;
  for (double s : {0.0, 0.3, 1.0, 2.0}) {
    CHECK((op.path_point(s) - c).norm() == Approx(0.375));
    CHECK(op.path_tangent(s).norm() == Approx(1.0));
    CHECK(op.path_tangent(s).dot(op.path_point(s) - c) == Approx(0.0).margin(1e-12));
  }
  // clockwise seen looking along −normal: angle decreases
  const Vec3 n = op.plane_normal();
  const Vec3 r0 = op.path_point(0.0) - c, r1 = op.path_point(0.01) - c;
  CHECK(n.dot(r0.cross(r1)) < 0.0);
  // preferred speed: 2 × (5.22) with σ = 0: 2·1.75·0.04/0.1958 = 0.7150 m/s
  CHECK(op.preferred_speed() == Approx(2 * 1.75 * 0.04 / 0.1958));
}

TEST_CASE("haptic: operator model: I-beam raster 600 × 300 mm and point-to-point with dwell", "[haptic][operator]") {
  OperatorModelParams p;
  p.path.kind = TaskPathKind::IBeamRaster;
  p.path.raster_pitch_m = 0.1;  // 4 passes of 0.6 m + 3 steps of 0.1 m
  OperatorModel op;
  REQUIRE(op.configure(p) == Status::Ok);
  CHECK(op.path_length() == Approx(4 * 0.6 + 3 * 0.1));
  CHECK((op.path_point(0.6) - (p.path.centre_m + Vec3{0, 0.6, 0})).norm() == Approx(0.0).margin(1e-12));
  CHECK((op.path_point(0.7) - (p.path.centre_m + Vec3{0, 0.6, 0.1})).norm() == Approx(0.0).margin(1e-12));
  CHECK(op.path_tangent(0.8).isApprox(-Vec3::UnitY(), 1e-12));  // boustrophedon: back along −u

  OperatorModelParams q;
  q.path.kind = TaskPathKind::PointToPoint;
  q.path.waypoint_count = 3;
  q.path.waypoints_uv[0] = Vec3{0, 0, 0};
  q.path.waypoints_uv[1] = Vec3{0.1, 0, 0};
  q.path.waypoints_uv[2] = Vec3{0.1, 0.1, 0};
  q.path.dwell_s = 0.2;
  q.start_delay_s = 0.0;
  q.xhm.sigma0_m = 0.0;  // no scatter: check the motion itself
  OperatorModel pp;
  REQUIRE(pp.configure(q) == Status::Ok);
  OperatorInput in;
  in.k_sc = 1.0;
  in.origin_world = pp.path_point(0.0);  // the cursor (grip at the centre) starts on the path: no approach
  int dwell_ticks = 0;
  bool finished = false;
  for (int i = 0; i < 10000 && !finished; ++i) {
    const OperatorOutput o = pp.step(in, kDt);
    if (o.speed == 0.0 && i > 0) ++dwell_ticks;
    finished = o.finished;
  }
  CHECK(finished);
  CHECK(dwell_ticks >= 2 * 200 - 2);  // dwelt at both later waypoints

  OperatorModelParams bad;
  bad.path.kind = TaskPathKind::PointToPoint;
  bad.path.waypoint_count = 1;
  CHECK(OperatorModel{}.configure(bad) == Status::InvalidArgument);
  bad.path.kind = TaskPathKind::CircularTrack;
  bad.path.radius_m = 0.0;
  CHECK(OperatorModel{}.configure(bad) == Status::InvalidArgument);
}

TEST_CASE("haptic: operator model: speed falls with opposing force, scatter follows (5.19)", "[haptic][operator]") {
  OperatorModelParams p = circle_operator(0.04, 7);
  p.start_delay_s = 0.0;
  OperatorModel op(p);
  OperatorInput in;
  in.k_sc = 25.0;
  in.origin_world = op.path_point(0.0);  // cursor on the start of the track: no approach
  const OperatorOutput free_run = op.step(in, kDt);
  REQUIRE_FALSE(free_run.approaching);
  CHECK(free_run.speed == Approx(op.preferred_speed()));
  // σ_op = b v/(G_x Z) + σ0 at zero force: 0.1958·0.7150/(1.75·4) + 0.0005675 = 0.020568 m
  CHECK(free_run.sigma_m == Approx(0.1958 * free_run.speed / (1.75 * 4) + 0.0005675));
  CHECK(free_run.sigma_m == Approx(0.020568).epsilon(1e-3));
  // At the XHM speed v_a (5.23) the scatter is exactly φ/Z_ac: the wanted accuracy.
  const double F = 2.0;
  CHECK(op.scatter_sigma(xhm_speed(p.xhm, 0.04, F), F) == Approx(0.04 / 4.0));
  // 3 N against the motion (tangent brought to the device frame): half speed
  const Vec3 t = op.path_tangent(free_run.speed * kDt);
  in.felt_force_device = -3.0 * t;
  const OperatorOutput resisted = op.step(in, kDt);
  CHECK(resisted.opposing_force_N == Approx(3.0));
  CHECK(resisted.speed == Approx(op.preferred_speed() / 2.0));
  CHECK(resisted.sigma_m == Approx(0.1958 * resisted.speed / (1.75 * 4) + p.xhm.k_pw_s_per_N * 3.0 * resisted.speed +
                                   p.xhm.sigma0_m));
}

TEST_CASE("haptic: operator model: no teleporting hand — approach from the cursor, then the path", "[haptic][operator]") {
  // Regression (fig-4-12-mapping, ibeam-blast): the first step used to aim at the start of the path
  // wherever the cursor was, so the grip jumped there in one tick (12 mm = 0.3 m of cursor at k_sc 25),
  // the controller's device guard saw a position jump and re-seated the cursor, the operator aimed
  // again from the new origin, and the grip ran away to the end of its reach.
  OperatorModelParams p;
  p.path.kind = TaskPathKind::PointToPoint;
  p.path.centre_m = Vec3{1.23, -0.2, 1.02};
  p.path.axis_u = Vec3::UnitY();
  p.path.axis_v = -Vec3::UnitZ();
  p.path.waypoint_count = 2;
  p.path.waypoints_uv[0] = Vec3{0, 0, 0};
  p.path.waypoints_uv[1] = Vec3{0.4, 0, 0};
  p.path.width_m = 0.1;
  p.start_delay_s = 0.0;
  p.xhm.sigma0_m = 0.0;
  p.xhm.Z_ac = 1e12;  // no scatter (the speed term b·v/(G_x Z_ac) vanishes): check the motion itself
  OperatorModel op(p);
  const Mat3 R = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  const double k = 25.0;
  const Vec3 grip0{0.002, -0.001, 0.0005};
  const Vec3 origin{0.95, 0.0, 1.0};
  op.hold_grip(grip0);
  const Vec3 cursor0 = origin + k * R * grip0;
  OperatorInput in;
  in.R_world_from_device = R;
  in.origin_world = origin;
  in.k_sc = k;
  const double v = p.max_speed_m_per_s;  // the approach is a transit at the operator's top speed (1 m/s)
  const double approach = (op.path_point(0.0) - cursor0).norm();
  Vec3 last_grip = grip0;
  double max_grip_step = 0.0;
  int approach_ticks = 0;
  OperatorOutput o;
  for (int i = 0; i < 3000; ++i) {
    o = op.step(in, kDt);
    max_grip_step = std::max(max_grip_step, (o.grip_device - last_grip).norm());
    last_grip = o.grip_device;
    if (o.approaching) ++approach_ticks;
    if (i == 0) {
      // the first aim is one speed step from the cursor, not at the path
      CHECK((o.intent_world - cursor0).norm() == Approx(v * kDt).epsilon(1e-6));
    }
  }
  // The approach takes length / speed, every grip step is one speed step of the cursor / k_sc.
  CHECK(approach > 0.3);
  CHECK(approach_ticks == Approx(approach / (v * kDt)).margin(1.0));
  CHECK(max_grip_step <= v * kDt / k * (1 + 1e-9));
  CHECK(o.finished);  // 0.4 m of path after the approach, well inside 3 s
}

TEST_CASE("haptic: operator model: the scatter offset is continuous when the hand stops and turns", "[haptic][operator]") {
  // Regression: the offset was σ_op(v)·(unit OU state), so it jumped when v dropped to 0 at a waypoint
  // (σ_op from ≈ 50 mm to σ0) and turned with the path at a corner — a 100 mm hand jump in one tick.
  OperatorModelParams p;
  p.seed = 3;
  p.path.kind = TaskPathKind::PointToPoint;
  p.path.waypoint_count = 3;
  p.path.waypoints_uv[0] = Vec3{0, 0, 0};
  p.path.waypoints_uv[1] = Vec3{0.6, 0, 0};
  p.path.waypoints_uv[2] = Vec3{0.6, 0.4, 0};
  p.path.width_m = 0.3;  // fast (capped at 1 m/s): σ_op = b·v/(G_x Z_ac) + σ0 = 0.1958·1/4 + 0.00057 = 49.5 mm
  p.path.dwell_s = 0.5;
  p.start_delay_s = 0.0;
  OperatorModel op(p);
  OperatorInput in;
  in.k_sc = 1.0;
  in.origin_world = op.path_point(0.0);
  const double a = std::exp(-kDt / p.scatter_correlation_s);
  const double q = std::sqrt(1.0 - a * a);
  Vec3 last = op.step(in, kDt).intent_world;
  double worst = 0.0;
  double sigma_max = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const OperatorOutput o = op.step(in, kDt);
    // One tick moves the aim by the path step, the decay of the offset and one noise increment:
    // |Δ| ≤ v·dt + (1 − a)·|offset| + q·σ_op·|N|; bounded here by v·dt + 6·q·σ_op + (1 − a)·6·σ_max.
    sigma_max = std::max(sigma_max, o.sigma_m);
    const double bound = o.speed * kDt + 6.0 * q * o.sigma_m + (1.0 - a) * 6.0 * sigma_max + 1e-12;
    worst = std::max(worst, (o.intent_world - last).norm() / bound);
    last = o.intent_world;
  }
  CHECK(sigma_max == Approx(0.1958 / 4 + 0.0005675));
  CHECK(worst <= 1.0);
}

TEST_CASE("haptic: operator model: same seed → bit-identical grip path — other seed differs", "[haptic][operator]") {
  auto trace = [](std::uint64_t seed) {
    OperatorModel op(circle_operator(0.04, seed));
    OperatorInput in;
    double acc = 0.0;
    Vec3 last = Vec3::Zero();
    for (int i = 0; i < 3000; ++i) {
      in.felt_force_device = Vec3{std::sin(i * 0.01), 0.0, 0.1};
      last = op.step(in, kDt).grip_device;
      acc += last.x() * 1.0 + last.y() * 3.0 + last.z() * 7.0;
    }
    return std::pair{acc, last};
  };
  const auto a = trace(42), b = trace(42), c = trace(43);
  CHECK(a.first == b.first);
  CHECK(a.second == b.second);
  CHECK(a.first != c.first);
}

TEST_CASE("haptic: lockstep HFSC: σ with HFSC below σ without at low and medium damping (Table 5.8)", "[haptic][operator][hil]") {
  // β1 / β2 joint damping of joints 2–3 (0.35, 0.7 N·m·s/rad), φ = 20 and 40 mm, 30 s each.
  for (double width : {0.02, 0.04}) {
    for (double beta : {0.35, 0.7}) {
      const Run off = run_track(beta, false, width, 11, 30.0);
      const Run on = run_track(beta, true, width, 11, 30.0);
      INFO("phi " << width * 1e3 << " mm, beta " << beta << ": sigma without " << off.sigma * 1e3 << " mm (v "
                  << off.speed << ", IP " << off.ip << "), with " << on.sigma * 1e3 << " mm (v " << on.speed
                  << ", IP " << on.ip << ", active " << on.hfsc_fraction * 100 << " %)");
      CHECK(on.sigma < off.sigma);
      CHECK(on.speed < off.speed);  // HFSC works by slowing the operator down
      CHECK(on.hfsc_fraction > 0.05);
      CHECK(on.ip > off.ip);  // Table 5.7: IP improves at low and medium resistance
    }
  }
}

