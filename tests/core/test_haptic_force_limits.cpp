// Force limits and stability (force_limits.hpp): soft limit, rate limit, sample guard, passivity.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "vf2/core/haptic/force_limits.hpp"
#include "vf2/core/haptic/random.hpp"

using namespace vf2;
using namespace vf2::haptic;

namespace {
const Vec3 kCap{0.7 * kKgfToN, 0.7 * kKgfToN, 1.8 * kKgfToN};
}

TEST_CASE("haptic: default capacity is Fig. 5.10: 0.7 kgf on X/Y, 1.8 kgf on Z", "[haptic][limits]") {
  ForceLimitParams p;
  CHECK(p.capacity_N.x() == Approx(6.864655));
  CHECK(p.capacity_N.y() == Approx(6.864655));
  CHECK(p.capacity_N.z() == Approx(17.65197));
}

TEST_CASE("haptic: soft limit passes forces below the knee unchanged", "[haptic][limits]") {
  const Vec3 f{3.0, -2.0, 10.0};  // ratios 0.437, 0.291, 0.567 < 0.8
  CHECK(soft_limit(f, kCap, 0.8) == f);
}

TEST_CASE("haptic: soft limit keeps the direction and stays inside every axis", "[haptic][limits]") {
  const Vec3 f{50.0, 10.0, -5.0};  // X ratio 7.28: far beyond capacity
  const Vec3 g = soft_limit(f, kCap, 0.8);
  CHECK(g.normalized().isApprox(f.normalized(), 1e-12));
  CHECK(std::abs(g.x()) < kCap.x());
  // Hand value: r = 50/6.864655 = 7.2837; g(r) = 0.8 + 0.2·tanh(6.4837/0.2) ≈ 1 → |g_x| ≈ cap_x.
  CHECK(std::abs(g.x()) == Approx(kCap.x()).epsilon(1e-6));
}

TEST_CASE("haptic: soft limit is continuous with continuous slope at the knee", "[haptic][limits]") {
  // Along the X axis: |out| as a function of |in| has slope 1 below the knee and 1 just above.
  const double knee_force = 0.8 * kCap.x();
  const double h = 1e-6;
  const double below = soft_limit(Vec3{knee_force - h, 0, 0}, kCap, 0.8).x();
  const double above = soft_limit(Vec3{knee_force + h, 0, 0}, kCap, 0.8).x();
  CHECK((above - below) / (2 * h) == Approx(1.0).epsilon(1e-4));
  // Hand value above the knee: r = 0.9 → g = 0.8 + 0.2·tanh(0.5) = 0.892423.
  const double out = soft_limit(Vec3{0.9 * kCap.x(), 0, 0}, kCap, 0.8).x();
  CHECK(out / kCap.x() == Approx(0.8 + 0.2 * std::tanh(0.5)).epsilon(1e-8));
}

TEST_CASE("haptic: the Z axis uses its own, larger capacity", "[haptic][limits]") {
  const Vec3 f{0.0, 0.0, 15.0};  // 15 N: above X capacity, ratio 0.85 of Z capacity
  const Vec3 g = soft_limit(f, kCap, 0.8);
  CHECK(g.z() == Approx(kCap.z() * (0.8 + 0.2 * std::tanh((15.0 / kCap.z() - 0.8) / 0.2))));
}

TEST_CASE("haptic: rate limit bounds the change of force per tick", "[haptic][limits]") {
  ForceLimitParams p;
  p.max_rate_N_per_s = 100.0;
  ForceLimiter lim(p);
  const double dt = 1e-3;
  REQUIRE(lim.apply(Vec3::Zero(), Vec3::Zero(), dt).fault == ForceFault::Recovering);
  const LimitedForce a = lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), dt);
  CHECK(a.fault == ForceFault::None);
  CHECK(a.rate_limited);
  CHECK(a.force.x() == Approx(0.1));  // 100 N/s · 1 ms
  const LimitedForce b = lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), dt);
  CHECK(b.force.x() == Approx(0.2));
}

TEST_CASE("haptic: non-finite inputs give zero force and a fault, then a ramp without a spike", "[haptic][limits]") {
  ForceLimiter lim{ForceLimitParams{}};
  const double dt = 1e-3;
  (void)lim.apply(Vec3::Zero(), Vec3::Zero(), dt);
  for (int i = 0; i < 200; ++i) (void)lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), dt);
  REQUIRE(lim.last_force().x() == Approx(5.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec3& bad_pos : {Vec3{nan, 0, 0}, Vec3{0, inf, 0}, Vec3{0, 0, -inf}}) {
    const LimitedForce r = lim.apply(Vec3{5.0, 0, 0}, bad_pos, dt);
    CHECK(r.fault == ForceFault::NonFiniteInput);
    CHECK(r.force.isZero(0.0));
  }
  // After a bad position the first good one only re-seats the reference.
  CHECK(lim.apply(Vec3{1.0, 0, 0}, Vec3::Zero(), dt).fault == ForceFault::Recovering);
  CHECK(lim.apply(Vec3{1.0, 0, 0}, Vec3::Zero(), dt).fault == ForceFault::None);
  const LimitedForce bad_force = lim.apply(Vec3{nan, 0, 0}, Vec3::Zero(), dt);
  CHECK(bad_force.fault == ForceFault::NonFiniteInput);
  CHECK(bad_force.force.isZero(0.0));
  CHECK(lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), dt).fault == ForceFault::Recovering);
  CHECK(lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), nan).fault == ForceFault::NonFiniteInput);
  CHECK(lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), 0.0).fault == ForceFault::NonFiniteInput);
  // Recovery: re-seat tick renders nothing, then the force ramps at the rate limit.
  CHECK(lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), dt).fault == ForceFault::Recovering);
  const LimitedForce r1 = lim.apply(Vec3{5.0, 0, 0}, Vec3::Zero(), dt);
  CHECK(r1.fault == ForceFault::None);
  CHECK(r1.force.norm() <= ForceLimitParams{}.max_rate_N_per_s * dt + 1e-12);
}

TEST_CASE("haptic: a position jump beyond the device's physical speed is a fault with zero force", "[haptic][limits]") {
  ForceLimitParams p;  // 3 m/s + 2 mm per tick allowed
  ForceLimiter lim(p);
  const double dt = 1e-3;
  (void)lim.apply(Vec3::Zero(), Vec3::Zero(), dt);
  for (int i = 0; i < 100; ++i) (void)lim.apply(Vec3{2.0, 0, 0}, Vec3::Zero(), dt);
  // 4.9 mm in 1 ms is possible (3 mm + 2 mm allowance), 5.1 mm is not.
  CHECK(lim.apply(Vec3{2.0, 0, 0}, Vec3{0.0049, 0, 0}, dt).fault == ForceFault::None);
  const LimitedForce j = lim.apply(Vec3{2.0, 0, 0}, Vec3{0.0049 + 0.0051, 0, 0}, dt);
  CHECK(j.fault == ForceFault::PositionJump);
  CHECK(j.force.isZero(0.0));
  // The next tick from the new place is accepted and starts from zero force.
  const LimitedForce n = lim.apply(Vec3{2.0, 0, 0}, Vec3{0.01, 0, 0}, dt);
  CHECK(n.fault == ForceFault::None);
  CHECK(n.force.norm() <= p.max_rate_N_per_s * dt + 1e-12);
}

TEST_CASE("haptic: one million random requests never exceed capacity on any axis and stay finite", "[haptic][limits]") {
  ForceLimitParams p;
  ForceLimiter lim(p);
  Rng rng(20261213);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Vec3 pos = Vec3::Zero();
  std::size_t faults = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    Vec3 f;
    const double kind = rng.uniform();
    for (int k = 0; k < 3; ++k) {
      // Mix of small, large and huge magnitudes, both signs.
      const double mag = kind < 0.4 ? rng.uniform(-10, 10) : kind < 0.8 ? rng.uniform(-1e3, 1e3) : rng.uniform(-1e300, 1e300);
      f[k] = mag;
    }
    if (rng.uniform() < 0.001) f[static_cast<int>(rng.uniform() * 3)] = nan;
    // Random walk of the grip with occasional jumps and NaNs.
    const double u = rng.uniform();
    if (u < 0.0005) pos.x() = nan;
    else if (u < 0.001) pos += Vec3{0.05, 0, 0};
    else {
      if (!pos.allFinite()) pos.setZero();
      pos += Vec3{rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)};
    }
    const double dt = rng.uniform() < 0.0005 ? -1.0 : 1e-3;
    const LimitedForce r = lim.apply(f, pos, dt);
    if (r.fault != ForceFault::None) ++faults;
    REQUIRE(r.force.allFinite());
    REQUIRE(std::abs(r.force.x()) <= p.capacity_N.x());
    REQUIRE(std::abs(r.force.y()) <= p.capacity_N.y());
    REQUIRE(std::abs(r.force.z()) <= p.capacity_N.z());
  }
  CHECK(faults > 1000);  // the fault paths were exercised too
}

TEST_CASE("haptic: passivity bound b > K·T/2 (Colgate & Schenkel)", "[haptic][limits]") {
  // k_vir = 40 N/m seen through k_sc = 43.5 → 1740 N/m at the hand; T = 1 ms → needs b > 0.87 N·s/m.
  const PassivityCheck ok = check_passivity(40.0 * 43.5, 1.0, 1e-3);
  CHECK(ok.passive);
  CHECK(ok.required_damping_Ns_per_m == Approx(0.87));
  CHECK(ok.max_stiffness_N_per_m == Approx(2000.0));
  const PassivityCheck bad = check_passivity(3000.0, 1.0, 1e-3);  // needs 1.5
  CHECK_FALSE(bad.passive);
  CHECK(bad.required_damping_Ns_per_m == Approx(1.5));
  // At 100 Hz the same stiffness needs ten times the damping.
  CHECK_FALSE(check_passivity(1740.0, 1.0, 1e-2).passive);
}

TEST_CASE("haptic: reseat(): the next sample is the reference without a jump check, force from zero",
          "[haptic][limits][bounds]") {
  ForceLimiter lim{ForceLimitParams{}};
  const double dt = 1e-3;
  (void)lim.apply(Vec3::Zero(), Vec3::Zero(), dt);
  for (int i = 0; i < 100; ++i) (void)lim.apply(Vec3{2.0, 0, 0}, Vec3::Zero(), dt);
  REQUIRE(lim.last_force().x() == Approx(2.0));
  lim.reseat();
  CHECK(lim.last_force().isZero(0.0));
  // 30 mm away (more than 3 mm + 2 mm): a new reference, not a jump; the force ramps up from zero.
  const LimitedForce a = lim.apply(Vec3{2.0, 0, 0}, Vec3{0.03, 0, 0}, dt);
  CHECK(a.fault == ForceFault::None);
  CHECK(a.force.norm() == Approx(ForceLimitParams{}.max_rate_N_per_s * dt));
  // Only one sample is exempt: a further 6 mm in one tick is a jump again.
  CHECK(lim.apply(Vec3{2.0, 0, 0}, Vec3{0.036, 0, 0}, dt).fault == ForceFault::PositionJump);
  // Without a reference (first sample, after a non-finite one) reseat() keeps the Recovering tick.
  ForceLimiter fresh{ForceLimitParams{}};
  fresh.reseat();
  CHECK(fresh.apply(Vec3{2.0, 0, 0}, Vec3{0.03, 0, 0}, dt).fault == ForceFault::Recovering);
  // A non-finite sample after reseat() is still refused.
  lim.reseat();
  CHECK(lim.apply(Vec3{2.0, 0, 0}, Vec3{std::nan(""), 0, 0}, dt).fault == ForceFault::NonFiniteInput);
}
