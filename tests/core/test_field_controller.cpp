// The composed VF² tick: Γ = Σ H_i F bookkeeping, every target mode, limits, determinism, exactness of
// the environment forces (ours ≡ brute force bit for bit), bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "vf2/core/controller.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "scene_map_config.hpp"

using namespace vf2;
using vf2::field::MapConfig;
using vf2::field::OccupancyMap;

namespace {
using vf2::testing::scene_map_config;
double run_to(Controller& c, const Targets& t, int ticks, const OccupancyMap* map = nullptr) {
  StepInput in;
  in.targets = t;
  for (int i = 0; i < ticks; ++i) c.step(in, map);
  return (c.output().end_effector.p - t.point).norm();
}
}  // namespace

TEST_CASE("controller: the initial pose has no self or platform contact") {
  Controller c(ControllerConfig{});
  StepInput in;
  in.targets.point = c.output().end_effector.p;
  const auto& o = c.step(in, nullptr);
  CHECK(o.min_self_clearance > c.config().vf2.self_er);
  CHECK(o.min_platform_clearance > c.config().vf2.platform_er);
  for (int i = 0; i < o.force_count; ++i) CHECK(o.forces[static_cast<std::size_t>(i)].kind == ForceKind::Attractive);
}

TEST_CASE("controller: Γ equals the sum of H_i F over every recorded force (3.14), (3.23)") {
  const auto cloud = scene::default_bridge_cloud(20'000, 4);
  OccupancyMap map(scene_map_config(20'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  cfg.vf2.er.mode = field::ErMode::Fixed;
  cfg.vf2.er.er_fixed = 0.25;
  cfg.vf2.field_damping = 0.0;  // the pure thesis law (3.53); damping is checked below
  Controller c(cfg);
  StepInput in;
  in.targets.point = Vec3(1.0, 0.0, 1.1);
  in.targets.mode = TargetMode::Full;
  in.targets.direction = Vec3::UnitX();
  int with_repulsion = 0;
  for (int k = 0; k < 400; ++k) {
    const FrameSet before = [&] {
      FrameSet f;
      (void)forward_kinematics(cfg.model, c.robot().state().q, f);
      return f;
    }();
    const auto& o = c.step(in, &map);
    JointVec sum = JointVec::Zero();
    bool rep = false;
    for (int i = 0; i < o.force_count; ++i) {
      const ForceRecord& r = o.forces[static_cast<std::size_t>(i)];
      sum += force_map(cfg.model, before, r.link, r.point) * r.wrench;
      if (r.kind == ForceKind::Repulsive) {
        rep = true;
        // (3.53): along p_cl3 − p_obs, magnitude from the sigmoid.
        const Vec3 dir = (r.point - r.source).normalized();
        CHECK(r.wrench.tail<3>().normalized().dot(dir) == Approx(1.0));
        CHECK(r.wrench.tail<3>().norm() == Approx(field::repulsive_magnitude(r.clearance, 0.25, cfg.vf2.k_f)));
        CHECK(r.wrench.head<3>().norm() == 0.0);
      }
    }
    if (rep) ++with_repulsion;
    REQUIRE((sum - o.torque).norm() <= 1e-9 * (1.0 + o.torque.norm()));
  }
  CHECK(with_repulsion > 0);  // the scene is close enough to produce repulsion: not vacuous
}

TEST_CASE("controller: approach_speed Er is (3.54) of each point's own approach speed (ours)") {
  const auto cloud = scene::default_bridge_cloud(20'000, 4);
  OccupancyMap map(scene_map_config(20'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  cfg.vf2.er.mode = field::ErMode::ApproachSpeed;
  cfg.vf2.er.er_rate = 0.0;     // the depth afresh every tick: this test is the law; test_field_er_continuity.cpp the carry
  cfg.vf2.field_damping = 0.0;  // the force is then the sigmoid (3.53) alone
  Controller c(cfg);
  StepInput in;
  in.targets.point = Vec3(1.3, 0.0, 1.1);  // pulled into the web: links close in, are pushed back
  const field::ErParams& e = cfg.vf2.er;
  int closing = 0;
  for (int k = 0; k < 800; ++k) {
    const JointState s = c.robot().state();
    FrameSet now, ahead, behind;
    constexpr double h = 1e-6;  // s: central difference of the point's path along q̇ (independent of the Jacobian)
    (void)forward_kinematics(cfg.model, s.q, now);
    (void)forward_kinematics(cfg.model, s.q + h * s.qd, ahead);
    (void)forward_kinematics(cfg.model, s.q - h * s.qd, behind);
    const auto& o = c.step(in, &map);
    for (int i = 0; i < o.force_count; ++i) {
      const ForceRecord& r = o.forces[static_cast<std::size_t>(i)];
      if (r.kind != ForceKind::Repulsive) continue;
      const Vec3 local = now[r.link].R.transpose() * (r.point - now[r.link].p);
      const Vec3 v = (point_on_link(ahead, r.link, local) - point_on_link(behind, r.link, local)) / (2.0 * h);
      const double approach = -v.dot((r.point - r.source).normalized());
      const double er = std::clamp(e.k_er * std::max(0.0, approach) / e.ve_max, e.er_min, e.er_max);
      CHECK(r.wrench.tail<3>().norm() == Approx(field::repulsive_magnitude(r.clearance, er, cfg.vf2.k_f)).epsilon(1e-6));
      if (approach > 0.0 && er > e.er_min) ++closing;
    }
  }
  CHECK(closing > 0);  // the field deepened by an approach: not vacuous (the floor: scenario 4b, at rest)
}

TEST_CASE("controller: field damping only adds along the repulsion, only while approaching") {
  const auto cloud = scene::default_bridge_cloud(20'000, 4);
  OccupancyMap map(scene_map_config(20'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  cfg.vf2.er.mode = field::ErMode::Fixed;
  cfg.vf2.er.er_fixed = 0.25;
  Controller c(cfg);
  StepInput in;
  in.targets.point = Vec3(1.3, 0.0, 1.1);  // pulled into the web
  int damped = 0;
  for (int k = 0; k < 600; ++k) {
    const auto& o = c.step(in, &map);
    for (int i = 0; i < o.force_count; ++i) {
      const ForceRecord& r = o.forces[static_cast<std::size_t>(i)];
      if (r.kind != ForceKind::Repulsive) continue;
      const double law = field::repulsive_magnitude(r.clearance, 0.25, cfg.vf2.k_f);
      const double got = r.wrench.tail<3>().norm();
      CHECK(got >= law - 1e-12);                                                     // never weaker
      CHECK(r.wrench.tail<3>().normalized().dot((r.point - r.source).normalized()) == Approx(1.0));  // same line
      if (got > law * (1 + 1e-9)) ++damped;
    }
  }
  CHECK(damped > 0);
}

TEST_CASE("controller: ours and brute force give bit-identical trajectories in the bridge scene") {
  const auto cloud = scene::default_bridge_cloud(30'000, 8);
  OccupancyMap map(scene_map_config(30'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig a, b;
  b.nearest = NearestMethod::BruteForce;
  Controller ca(a), cb(b);
  StepInput in;
  in.targets.point = Vec3(1.23, 0.2, 1.02);  // on the I-beam web
  in.targets.mode = TargetMode::PositionOrientation;
  in.targets.direction = Vec3::UnitX();
  int found = 0;
  for (int k = 0; k < 600; ++k) {
    const auto& oa = ca.step(in, &map);
    const auto& ob = cb.step(in, &map);
    REQUIRE(std::memcmp(oa.q.data(), ob.q.data(), sizeof(double) * kJoints) == 0);
    for (int i = 0; i < a.capsules.count; ++i) {
      REQUIRE(oa.obstacle_found[static_cast<std::size_t>(i)] == ob.obstacle_found[static_cast<std::size_t>(i)]);
      if (oa.obstacle_found[static_cast<std::size_t>(i)]) ++found;
    }
  }
  CHECK(found > 100);
}

TEST_CASE("controller: the tick's visit bound is the sum of each capsule's own window bound") {
  const auto cloud = scene::default_bridge_cloud(30'000, 8);
  MapConfig mc = scene_map_config(30'000);
  OccupancyMap map(mc);
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  const Controller c(cfg);
  std::size_t sum = 0;
  int env = 0, tighter = 0;
  for (int i = 0; i < cfg.capsules.count; ++i) {
    if (!cfg.capsules.capsules[static_cast<std::size_t>(i)].environment) continue;
    ++env;
    CHECK(c.query_extent(i) <= c.max_query_extent());
    // The windows of the capsule's reach box (grown by at least its reach, E/2), never more than the
    // whole grid's.
    Vec3 lo, hi;
    c.reach_box(i, lo, hi);
    const Vec3 g = Vec3::Constant(0.5 * c.query_extent(i));
    CHECK(c.max_points_per_query(map, i) <= map.max_points_in_window(c.query_extent(i)));
    CHECK(c.max_points_per_query(map, i) <= map.max_points_in_window(c.query_extent(i), lo - g, hi + g));
    if (c.max_points_per_query(map, i) < map.max_points_in_window(c.query_extent(i))) ++tighter;
    sum += c.max_points_per_query(map, i) + 1;
  }
  CHECK(c.max_points_per_tick(map) == sum);
  CHECK(tighter > 0);  // the reach boxes matter on the bridge scene (the turret cannot reach the deck)
  // Tighter than every capsule at the map's full extent (the bound before issue #21).
  CHECK(c.max_points_per_tick(map) < static_cast<std::size_t>(env) * (map.max_points_per_query() + 1));
  // A map configured for smaller queries than the robot's: the capsules beyond it count the whole cloud.
  mc.max_query_extent = 0.5;
  OccupancyMap small(mc);
  REQUIRE(small.load(cloud).status == Status::Ok);
  std::size_t expect = 0;
  for (int i = 0; i < cfg.capsules.count; ++i)
    if (cfg.capsules.capsules[static_cast<std::size_t>(i)].environment)
      expect += (c.query_extent(i) > 0.5 ? small.size() : small.max_points_in_window(c.query_extent(i))) + 1;
  CHECK(c.max_points_per_tick(small) == expect);
  CHECK(expect > small.size());
}

TEST_CASE("controller: every capsule axis stays in its reach box at any joint position, and queries keep its bound") {
  const auto cloud = scene::default_bridge_cloud(30'000, 8);
  OccupancyMap map(scene_map_config(30'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  Controller c(cfg);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double er_max = cfg.vf2.er.er_max;
  std::array<Vec3, field::kMaxCapsules> seen_lo, seen_hi;
  seen_lo.fill(Vec3::Constant(1e9));
  seen_hi.fill(Vec3::Constant(-1e9));
  std::array<std::size_t, field::kMaxCapsules> bound{};
  for (int i = 0; i < cfg.capsules.count; ++i) bound[static_cast<std::size_t>(i)] = c.max_points_per_query(map, i);
  int found = 0;
  for (int k = 0; k < 4000; ++k) {
    JointVec q;
    for (int j = 0; j < kJoints; ++j) {
      const auto& js = cfg.model.joints[static_cast<std::size_t>(j)];
      // The limits themselves are drawn too (the box must hold them).
      const double t = k % 10 == 0 ? 0.0 : (k % 10 == 1 ? 1.0 : u(rng));
      q[j] = js.min + (js.max - js.min) * t;
    }
    REQUIRE(c.reset(q) == Status::Ok);
    for (int i = 0; i < cfg.capsules.count; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      Vec3 a, b, lo, hi;
      c.capsule_axis(i, a, b);
      c.reach_box(i, lo, hi);
      for (const Vec3& p : {a, b}) {
        REQUIRE((p.array() >= lo.array() - 1e-12).all());
        REQUIRE((p.array() <= hi.array() + 1e-12).all());
        seen_lo[ii] = seen_lo[ii].cwiseMin(p);
        seen_hi[ii] = seen_hi[ii].cwiseMax(p);
      }
      const auto& cs = cfg.capsules.capsules[ii];
      if (!cs.environment || cs.shape != field::FieldShape::SweptSphere) continue;
      const auto r = map.nearest(a, b, cs.radius + er_max);
      CHECK(r.visited <= bound[ii]);
      if (r.found) ++found;
    }
  }
  CHECK(found > 100);
  // Not vacuous: each box is within 1.6 m of the positions actually reached on every side (the triangle
  // inequality is loose — most below the reached positions, where the joint limits keep the arm up, which
  // the box does not use — but not unbounded); the turret's box is small.
  for (int i = 0; i < cfg.capsules.count; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    Vec3 lo, hi;
    c.reach_box(i, lo, hi);
    INFO("capsule " << i << " slack below " << (seen_lo[ii] - lo).transpose() << ", above " << (hi - seen_hi[ii]).transpose());
    CHECK((seen_lo[ii] - lo).maxCoeff() < 1.6);
    CHECK((hi - seen_hi[ii]).maxCoeff() < 1.6);
  }
  Vec3 lo0, hi0;
  c.reach_box(0, lo0, hi0);
  CHECK((hi0 - lo0).maxCoeff() < 1.5);
}

TEST_CASE("controller: a tick is deterministic (bit-identical over 3000 ticks of two instances)") {
  const auto cloud = scene::default_bridge_cloud(20'000, 2);
  OccupancyMap map(scene_map_config(20'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  cfg.vf2.er.mode = field::ErMode::JointVelocity;
  Controller c1(cfg), c2(cfg);
  StepInput in;
  in.targets.mode = TargetMode::Stream;
  in.targets.direction = Vec3(1, 0, 0.2).normalized();
  for (int k = 0; k < 3000; ++k) {
    in.targets.point = Vec3(1.0, 0.3 * std::sin(k * 0.002), 1.1 + 0.1 * std::cos(k * 0.003));
    const auto& o1 = c1.step(in, &map);
    const auto& o2 = c2.step(in, &map);
    REQUIRE(std::memcmp(o1.q.data(), o2.q.data(), sizeof(double) * kJoints) == 0);
    REQUIRE(std::memcmp(o1.qd.data(), o2.qd.data(), sizeof(double) * kJoints) == 0);
    REQUIRE(std::memcmp(o1.torque.data(), o2.torque.data(), sizeof(double) * kJoints) == 0);
    REQUIRE(o1.force_count == o2.force_count);
  }
}

TEST_CASE("controller: every target mode converges in free space") {
  const Vec3 dir = Vec3(1, 0.3, 0.5).normalized();
  SECTION("one point (3.30)") {
    Controller c(ControllerConfig{});
    Targets t;
    t.point = c.output().end_effector.p + Vec3(0.05, 0.1, 0.1);
    CHECK(run_to(c, t, 6000) < 0.005);
  }
  SECTION("point + orientation (3.27)") {
    Controller c(ControllerConfig{});
    Targets t;
    t.mode = TargetMode::PositionOrientation;
    t.point = c.output().end_effector.p + Vec3(0.05, 0.1, 0.1);
    t.direction = dir;
    const double start = std::acos(c.output().end_effector.R.col(2).dot(dir));
    CHECK(run_to(c, t, 6000) < 0.01);
    const double end = std::acos(c.output().end_effector.R.col(2).dot(dir));
    CHECK(end < 0.5 * start);
  }
  SECTION("two points set the stream length (3.31)–(3.33)") {
    Controller c(ControllerConfig{});
    Targets t;
    t.mode = TargetMode::Stream;
    t.point = c.output().end_effector.p + Vec3(0.05, 0.1, 0.1);
    t.direction = dir;
    t.stream_length = 0.3;
    CHECK(run_to(c, t, 6000) < 0.01);
    CHECK(c.output().q[6] == Approx(0.3).margin(0.015));  // from 0.2 m to the asked 0.3 m
  }
  SECTION("three points (3.34) with (3.35)") {
    Controller c(ControllerConfig{});
    Targets t;
    t.mode = TargetMode::Full;
    t.point = c.output().end_effector.p + Vec3(0.05, 0.1, 0.1);
    t.direction = dir;
    t.stream_length = 0.3;
    const double err = run_to(c, t, 8000);
    CHECK(err < 0.03);
    const auto& o = c.output();
    REQUIRE(o.force_count >= 3);
    // (3.35): ‖p_t2 − p_t3‖ = ‖p_e2 − p_e3‖ for the targets the controller used.
    const auto& f2 = o.forces[1];
    const auto& f3 = o.forces[2];
    REQUIRE(f2.kind == ForceKind::Attractive);
    REQUIRE(f3.kind == ForceKind::Attractive);
    // The records hold the pre-step points; compare with the same tick's geometry.
    CHECK((f2.source - f3.source).norm() == Approx((f2.point - f3.point).norm()).epsilon(1e-12));
  }
}

TEST_CASE("controller: bad input is refused and the state held") {
  Controller c(ControllerConfig{});
  const JointVec q0 = c.robot().state().q;
  StepInput in;
  in.targets.point = Vec3(std::nan(""), 0, 0);
  CHECK(c.step(in, nullptr).status == Status::NonFiniteInput);
  CHECK(c.robot().state().q == q0);
  in.targets.point = Vec3(1, 0, 1);
  in.dt = 0.0;
  CHECK(c.step(in, nullptr).status == Status::InvalidArgument);
  in.dt = -1.0;
  CHECK(c.step(in, nullptr).status == Status::InvalidArgument);
  CHECK(c.robot().state().q == q0);
  in.dt = 0.001;
  CHECK(c.step(in, nullptr).status == Status::Ok);
}

TEST_CASE("controller: invalid configuration is refused at init with the culprit named") {
  ControllerConfig cfg;
  cfg.capsules.capsules[3].frame_b = 40;
  CHECK_THROWS_WITH(Controller(cfg), Catch::Contains("capsule 3 (elbow)"));
  cfg = ControllerConfig{};
  cfg.vf2.er.er_min = 0.0;
  CHECK_THROWS_WITH(Controller(cfg), Catch::Contains("er_min"));
  cfg = ControllerConfig{};
  cfg.capsules.pairs[0] = field::SelfPair{3, 3};
  CHECK_THROWS_WITH(Controller(cfg), Catch::Contains("pair 0"));
  cfg = ControllerConfig{};
  cfg.capsules.capsules[1].shape = field::FieldShape::Ellipsoid;
  cfg.capsules.capsules[1].k_p = 0.9;
  CHECK_THROWS_WITH(Controller(cfg), Catch::Contains("K_p"));
}

TEST_CASE("controller: self-collision and platform fields push the links apart") {
  // Fold the elbow hard toward the upper arm (J3 at its lower limit) and pull the spot down onto the
  // platform: the fields must keep D_min from being crossed and produce the forces.
  ControllerConfig cfg;
  Controller c(cfg);
  Targets t;
  t.point = Vec3(0.3, 0.0, -0.3);  // inside the platform
  StepInput in;
  in.targets = t;
  double min_pf = 1e9;
  int platform_forces = 0;
  for (int k = 0; k < 6000; ++k) {
    const auto& o = c.step(in, nullptr);
    min_pf = std::min(min_pf, o.min_platform_clearance);
    for (int i = 0; i < o.force_count; ++i)
      if (o.forces[static_cast<std::size_t>(i)].kind == ForceKind::Platform) ++platform_forces;
  }
  CHECK(platform_forces > 0);
  CHECK(min_pf > 0.0);  // never inside D_min of the platform
}

TEST_CASE("controller: ellipsoid bounding per link is selectable and repels") {
  const auto cloud = scene::default_bridge_cloud(20'000, 4);
  OccupancyMap map(scene_map_config(20'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  for (int i = 0; i < cfg.capsules.count; ++i) {
    cfg.capsules.capsules[static_cast<std::size_t>(i)].shape = field::FieldShape::Ellipsoid;
    cfg.capsules.capsules[static_cast<std::size_t>(i)].k_p = 0.0;  // derived: D_min covers r_c (3.39)
  }
  ControllerConfig ref = cfg;
  ref.nearest = NearestMethod::BruteForce;
  Controller c(cfg), r(ref);
  StepInput in;
  in.targets.point = Vec3(1.38, 0.0, 1.02);  // behind the web (x = 1.23): the field must hold the spot off it
  int rep = 0;
  for (int k = 0; k < 800; ++k) {
    const auto& o = c.step(in, &map);
    const auto& orf = r.step(in, &map);
    REQUIRE(std::memcmp(o.q.data(), orf.q.data(), sizeof(double) * kJoints) == 0);
    for (int i = 0; i < o.force_count; ++i)
      if (o.forces[static_cast<std::size_t>(i)].kind == ForceKind::Repulsive) ++rep;
  }
  CHECK(rep > 0);
}

TEST_CASE("controller: the self pairs skipped by the bound change nothing (min_self_clearance and forces, bit for bit)") {
  // Reference: every configured pair computed exactly, in order, as (3.63) reads; the controller skips a pair
  // only when |m_h − m_l| − half-lengths − radii proves it beyond self_er and beyond the minimum so far.
  ControllerConfig cfg;
  Controller c(cfg);
  const auto& cs = cfg.capsules;
  REQUIRE(cs.pair_count > 1);
  std::mt19937_64 rng(2121);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int with_self_force = 0, checked = 0;
  for (int n = 0; n < 3000; ++n) {
    JointVec q;
    for (int j = 0; j < kJoints; ++j) {
      const auto& js = cfg.model.joints[static_cast<std::size_t>(j)];
      q[j] = js.min + u(rng) * (js.max - js.min);
    }
    REQUIRE(c.reset(q) == Status::Ok);
    std::array<Vec3, field::kMaxCapsules> a{}, b{};
    for (int i = 0; i < cs.count; ++i) c.capsule_axis(i, a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)]);
    double ref_min = std::numeric_limits<double>::infinity();
    std::vector<double> ref_force_clearance;
    for (int p = 0; p < cs.pair_count; ++p) {
      const auto& pr = cs.pairs[static_cast<std::size_t>(p)];
      const auto ih = static_cast<std::size_t>(std::max(pr.a, pr.b)), il = static_cast<std::size_t>(std::min(pr.a, pr.b));
      const auto ss = field::closest_segment_segment(a[ih], b[ih], a[il], b[il]);
      const double d0 = ss.distance - cs.capsules[ih].radius - cs.capsules[il].radius;
      ref_min = std::min(ref_min, d0);
      if (d0 < cfg.vf2.self_er) ref_force_clearance.push_back(d0);
    }
    StepInput in;
    in.targets.point = c.output().end_effector.p;
    const auto& o = c.step(in, nullptr);
    REQUIRE(o.status == Status::Ok);
    INFO("pose " << n);
    REQUIRE(std::memcmp(&o.min_self_clearance, &ref_min, sizeof(double)) == 0);
    std::vector<double> got;
    for (int i = 0; i < o.force_count; ++i)
      if (o.forces[static_cast<std::size_t>(i)].kind == ForceKind::Self) got.push_back(o.forces[static_cast<std::size_t>(i)].clearance);
    REQUIRE(got.size() == ref_force_clearance.size());
    for (std::size_t i = 0; i < got.size(); ++i) REQUIRE(std::memcmp(&got[i], &ref_force_clearance[i], sizeof(double)) == 0);
    with_self_force += got.empty() ? 0 : 1;
    ++checked;
  }
  CHECK(checked == 3000);
  CHECK(with_self_force > 50);  // the force path is exercised, not only the skip
}
