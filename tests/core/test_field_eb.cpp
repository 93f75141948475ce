// Ellipsoid bounding (3.37)–(3.46) in the controller: the ellipsoid's size and Er in the units the
// equations need, D_min covering the link, and an obstacle inside the link repelled at least as hard as
// by the swept-sphere capsule of the same link (issue #17).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "vf2/core/controller.hpp"

using namespace vf2;
using vf2::field::OccupancyMap;

namespace {
// The nozzle tip alone (frame 12 → 97 mm beyond it, r_c = 30 mm): no self pairs, no platform, so the only
// field force is the environment's.
ControllerConfig nozzle_tip_only(field::FieldShape shape) {
  ControllerConfig cfg;
  field::CapsuleSet set;
  set.capsules[0] = field::thesis_capsules().capsules[7];
  REQUIRE(std::string(set.capsules[0].name.data()) == "nozzle_tip");
  set.capsules[0].shape = shape;
  set.count = 1;
  set.pair_count = 0;
  cfg.capsules = set;
  cfg.platform.enabled = false;
  return cfg;
}

// One obstacle point `from_axis` metres from the middle of the capsule's axis (at the initial pose).
std::vector<MapPoint> point_beside_middle(const Controller& c, double from_axis) {
  Vec3 a, b;
  c.capsule_axis(0, a, b);
  const Vec3 axis = (b - a).normalized();
  const Vec3 perp = axis.cross(Vec3::UnitY()).normalized();
  const Vec3 p = 0.5 * (a + b) + from_axis * perp;
  return {p.cast<float>()};
}

// The magnitude of the one repulsive force of the first tick (0 if none).
double first_tick_repulsion(const ControllerConfig& cfg, double from_axis) {
  Controller c(cfg);
  field::MapConfig mc;
  mc.max_points = 1;
  OccupancyMap map(mc);
  const auto cloud = point_beside_middle(c, from_axis);
  REQUIRE(map.load(cloud).status == Status::Ok);
  StepInput in;
  in.targets.point = c.output().end_effector.p;  // at rest on the target: no attractive pull, qd = 0
  const StepOutput& o = c.step(in, &map);
  REQUIRE(o.status == Status::Ok);
  double m = 0.0;
  for (int i = 0; i < o.force_count; ++i) {
    const ForceRecord& r = o.forces[static_cast<std::size_t>(i)];
    if (r.kind == ForceKind::Repulsive) m = std::max(m, r.wrench.tail<3>().norm());
  }
  return m;
}
}  // namespace

TEST_CASE("EB: an obstacle 5 mm inside the link gets at least the SSB's force (issue #17)", "[field][eb]") {
  // Nozzle tip: L = 97 mm, r_c = 30 mm, K_f = 30 N, Er = er_min = 50 mm (speed mode at rest). The obstacle is
  // 25 mm from the middle of the axis, 5 mm inside the link's surface.
  // SSB (3.53): d0 = −5 mm, 30 − 30/(1 + e^{−10(−0.005 − 0.025)/0.05}) = 30·(1 − 1/(1 + e⁶)) = 29.9258 N.
  const double ssb = first_tick_repulsion(nozzle_tip_only(field::FieldShape::SweptSphere), 0.025);
  CHECK(ssb == Approx(30.0 * (1.0 - 1.0 / (1.0 + std::exp(6.0)))).epsilon(1e-6));
  // EB with the capsule's defaults. Before the fix: K_p = 1.05 and Er = 0.05 read as a ratio, so
  // d_max = 1.10·97 mm = 106.7 mm while ‖R1‖ + ‖R2‖ = 2·√(48.5² + 25²) mm = 109.1 mm: outside D_max, 0 N.
  // Now K_p = 1 + 2·30/97 = 1.618557 (D_min through the capsule's end-cap tips) and Er = 2·50/97 = 1.030928:
  // Cx = 109.13/97 = 1.125035, inside D_min; (3.45): 30 − 30/(1 + e^{−10(Cx − K_p − Er/2)/Er}) with the
  // exponent 10·1.008986/1.030928 = 9.787 → 29.99832 N.
  const double eb = first_tick_repulsion(nozzle_tip_only(field::FieldShape::Ellipsoid), 0.025);
  CHECK(eb >= ssb);
  const double L = 0.097, cx = 2.0 * std::hypot(0.0485, 0.025) / L, kp = 1.0 + 0.06 / L, er = 0.1 / L;
  CHECK(kp == Approx(1.618557).epsilon(1e-6));
  CHECK(cx == Approx(1.125035).epsilon(1e-6));
  CHECK(eb == Approx(30.0 - 30.0 / (1.0 + std::exp(-10.0 * (cx - kp - 0.5 * er) / er))).epsilon(1e-6));
  CHECK(eb == Approx(29.99832).epsilon(1e-6));
}

TEST_CASE("EB: K_p and Er as ratios of the axis length, derived from r_c and the depth in metres", "[field][eb]") {
  // L = 97 mm, r_c = 30 mm, Er = 50 mm.
  const field::EllipsoidShape d = field::ellipsoid_shape(0.097, 0.0, 0.030, 0.050);
  CHECK(d.k_p == Approx(1.0 + 0.060 / 0.097).epsilon(1e-15));
  CHECK(d.er == Approx(0.100 / 0.097).epsilon(1e-15));
  CHECK(d.d_min == Approx(0.157).epsilon(1e-12));  // L + 2 r_c: through the end-cap tips of the capsule
  CHECK(d.d_max == Approx(0.257).epsilon(1e-12));  // d_min + 2·Er: Er metres beyond D_min along the axis
  // D_min covers the capsule: the middle of its surface is inside (sum 2·√(48.5² + 30²) = 114.06 mm < 157).
  CHECK(field::ellipsoid_ratio(Vec3(0.0485, 0.030, 0), Vec3::Zero(), Vec3(0.097, 0, 0)) < d.k_p);
  // ... and so does the end-cap tip, exactly on D_min.
  CHECK(field::ellipsoid_ratio(Vec3(0.127, 0, 0), Vec3::Zero(), Vec3(0.097, 0, 0)) == Approx(d.k_p).epsilon(1e-12));
  // A configured K_p is kept.
  const field::EllipsoidShape k = field::ellipsoid_shape(0.4, 1.3, 0.05, 0.05);
  CHECK(k.k_p == 1.3);
  CHECK(k.d_max == Approx(1.3 * 0.4 + 0.1).epsilon(1e-12));
  CHECK(field::ellipsoid_cover_k_p(0.097, 0.030) == Approx(1.618557).epsilon(1e-6));
}

TEST_CASE("EB: the field is at least Er deep beyond D_min all round (the SSB's D_max lies inside EB's)",
          "[field][eb]") {
  // Along the axis EB's D_max lies exactly r_c + Er = 80 mm beyond an end (the capsule's D_max there); beside
  // the axis it lies farther out, so every point of the capsule's D_max is inside EB's.
  const Vec3 a = Vec3::Zero(), b(0.097, 0, 0);
  const field::EllipsoidShape d = field::ellipsoid_shape(0.097, 0.0, 0.030, 0.050);
  CHECK(field::ellipsoid_field(Vec3(0.097 + 0.0801, 0, 0), a, b, d.k_p, d.er, 30.0).magnitude == 0.0);
  CHECK(field::ellipsoid_field(Vec3(0.097 + 0.0799, 0, 0), a, b, d.k_p, d.er, 30.0).magnitude > 0.0);
  for (int i = 0; i <= 20; ++i) {
    const double u = 0.097 * i / 20.0;
    CHECK(field::ellipsoid_field(Vec3(u, 0.080 - 1e-9, 0), a, b, d.k_p, d.er, 30.0).magnitude > 0.0);
  }
}

TEST_CASE("EB: a configured K_p whose D_min does not cover the link is refused at init", "[field][eb]") {
  ControllerConfig cfg = nozzle_tip_only(field::FieldShape::Ellipsoid);
  cfg.capsules.capsules[0].k_p = 1.05;  // K_p·L = 101.85 mm < L + 2 r_c = 157 mm
  CHECK_THROWS_WITH(Controller(cfg),
                    "controller: capsule 0 (nozzle_tip): ellipsoid D_min does not cover the link: K_p·L = 101.85 mm "
                    "< L + 2·r_c = 157.00 mm at its shortest axis L = 97.00 mm (3.39); K_p ≥ 1.62 needed, or 0 = "
                    "derived");
  cfg.capsules.capsules[0].k_p = 1.62;  // covers: 157.14 mm
  CHECK_NOTHROW(Controller(cfg));
  cfg.capsules.capsules[0].k_p = 0.9;
  CHECK_THROWS_WITH(Controller(cfg), Catch::Contains("K_p must be > 1 (3.39), or 0 = derived"));
}
