// The controller's two teleop-mode switches (issue #17): the held spot's slope (Targets::spot_held,
// vf2.attractive.k_s_held) and J7 held in position mode (Targets::hold_stream_length), each against
// hand-worked values of (3.28) and against the behaviour without it (the negative control).
#include <catch2/catch.hpp>

#include <cmath>

#include "vf2/core/controller.hpp"

using namespace vf2;

namespace {
const ForceRecord* attraction(const StepOutput& o, int point) {
  for (int i = 0; i < o.force_count; ++i) {
    const ForceRecord& r = o.forces[static_cast<std::size_t>(i)];
    if (r.kind == ForceKind::Attractive && r.capsule == point) return &r;
  }
  return nullptr;
}
}  // namespace

TEST_CASE("controller: a held spot is attracted with k_s_held, (3.28) by hand", "[controller][teleop]") {
  // K_att 5 N, ε0 1e-4, d = 5 mm. K_s 2000 /m: 5/(1 + e^-10/1e-4) = 5/(1 + 0.453999) = 3.43878 N.
  // K_s 200 /m (not held): 5/(1 + e^-1/1e-4) = 5/(1 + 3678.794) = 0.0013588 N: the dead zone.
  Controller c(ControllerConfig{});
  const Vec3 spot = c.output().end_effector.p;
  const Vec3 n_e = c.output().end_effector.R.col(2);
  StepInput in;
  in.targets.mode = TargetMode::Stream;
  in.targets.direction = n_e;
  in.targets.stream_length = c.robot().state().q[kJoints - 1];
  Vec3 side = n_e.cross(Vec3::UnitZ());
  if (side.norm() < 0.3) side = n_e.cross(Vec3::UnitY());
  in.targets.point = spot + 0.005 * side.normalized();

  Controller held(ControllerConfig{});
  in.targets.spot_held = true;
  const ForceRecord* h = attraction(held.step(in, nullptr), 0);
  REQUIRE(h != nullptr);
  CHECK(h->clearance == Approx(0.005).margin(1e-12));
  CHECK(h->wrench.tail<3>().norm() == Approx(3.43878).epsilon(1e-5));

  in.targets.spot_held = false;
  const ForceRecord* f = attraction(c.step(in, nullptr), 0);
  REQUIRE(f != nullptr);
  CHECK(f->wrench.tail<3>().norm() == Approx(0.0013588).epsilon(1e-4));
  // The axis point (frame 12) is held too (the two-point modes' axis point takes k_s_held, boards/README.md):
  // (3.28) at its own distance with 2000 /m held, 200 /m not.
  const ForceRecord* axis_held = attraction(held.output(), 1);
  const ForceRecord* axis_free = attraction(c.output(), 1);
  REQUIRE(axis_held != nullptr);
  REQUIRE(axis_free != nullptr);
  const auto sigmoid = [](double k_s, double d) { return 5.0 / (1.0 + std::exp(-k_s * d) / 1e-4); };
  CHECK(axis_held->wrench.tail<3>().norm() == Approx(sigmoid(2000.0, axis_held->clearance)).epsilon(1e-5));
  CHECK(axis_free->wrench.tail<3>().norm() == Approx(sigmoid(200.0, axis_free->clearance)).epsilon(1e-4));
}

TEST_CASE("controller: position mode with hold_stream_length keeps J7 at the stream length, without it (3.30) moves J7",
          "[controller][teleop]") {
  // A target 60 mm beyond the spot along the stream: (3.30) alone lengthens J7 (the cheapest way there);
  // held, J7 stays and J1-J6 carry the spot.
  ControllerConfig cfg;
  const double q7 = cfg.q_initial[kJoints - 1];
  Controller free_j7(cfg), held(cfg);
  StepInput in;
  in.targets.mode = TargetMode::Position;
  in.targets.point = free_j7.output().end_effector.p + 0.06 * free_j7.output().end_effector.R.col(2);
  in.targets.stream_length = q7;
  for (int k = 0; k < 3000; ++k) (void)free_j7.step(in, nullptr);
  in.targets.hold_stream_length = true;
  double worst_share = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const StepOutput& o = held.step(in, nullptr);
    REQUIRE(std::fabs(o.stream_hold) <= cfg.vf2.attractive.k_att1);  // within K_att: one point's pull ((4.36))
    worst_share = std::fmax(worst_share, std::fabs(o.stream_hold_replaced));
  }
  const double free_dq7 = free_j7.robot().state().q[kJoints - 1] - q7;
  const double held_dq7 = held.robot().state().q[kJoints - 1] - q7;
  INFO("J7 moved " << free_dq7 * 1e3 << " mm free, " << held_dq7 * 1e3 << " mm held");
  CHECK(free_dq7 > 0.01);                 // the thesis's (3.30): J7 takes a share of the 60 mm (14.9 mm measured)
  CHECK(std::fabs(held_dq7) < 0.003);     // held: within k_s_held's 2.3 mm dead zone (and a little)
  CHECK(worst_share > 0.0);               // the spot's share on J7 was there and was replaced
  // Both reach the target (J1-J6 carry it when J7 is held).
  CHECK((held.output().end_effector.p - in.targets.point).norm() < 0.03);
  CHECK((free_j7.output().end_effector.p - in.targets.point).norm() < 0.03);
  // Γ on J7 is the hold alone (the spot's share left out), on J1-J6 unchanged bookkeeping.
  CHECK(held.output().torque[kJoints - 1] == Approx(held.output().stream_hold).margin(1e-12));
}
