// The virtual robot Γ = I q̈ + β q̇ + κ q (3.7), limits, refusal of non-finite input, determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "vf2/core/dynamics.hpp"

using namespace vf2;

namespace {
RobotModel free_model(double inertia, double damping, double stiffness) {
  RobotModel m = thesis_vm6083_model();
  for (auto& j : m.joints) {
    j.inertia = inertia;
    j.damping = damping;
    j.stiffness = stiffness;
    j.max_speed = 1e3;
    j.min = -1e3;
    j.max = 1e3;
  }
  return m;
}
double kinetic_energy(const JointVec& I, const JointVec& qd) { return 0.5 * (I.array() * qd.array().square()).sum(); }
}  // namespace

TEST_CASE("With Γ = 0, κ = 0, β > 0 the kinetic energy never increases", "[dynamics][3.7]") {
  const RobotModel m = free_model(0.3, 0.5, 0.0);
  VirtualRobot r(m);
  REQUIRE(r.reset(JointVec::Zero()) == Status::Ok);
  // Give it speed with a torque pulse, then let it coast.
  JointVec pulse;
  pulse << 5, -4, 3, -2, 1, -0.5, 2;
  for (int i = 0; i < 50; ++i) REQUIRE(r.step(pulse, 1e-3) == Status::Ok);
  const JointVec I = JointVec::Constant(0.3);
  double e = kinetic_energy(I, r.state().qd);
  REQUIRE(e > 0.0);
  for (int i = 0; i < 20000; ++i) {
    REQUIRE(r.step(JointVec::Zero(), 1e-3) == Status::Ok);
    const double e2 = kinetic_energy(I, r.state().qd);
    REQUIRE(e2 <= e);
    e = e2;
  }
  REQUIRE(e < 1e-6);
}

TEST_CASE("A step torque converges to κ⁻¹Γ where κ > 0", "[dynamics][3.7]") {
  // Deliberately stiff: ω_n = sqrt(κ/I) = 1000 rad/s, where explicit Euler at 1 kHz would diverge.
  const RobotModel m = free_model(0.01, 0.2, 1e4);
  VirtualRobot r(m);
  REQUIRE(r.reset(JointVec::Zero()) == Status::Ok);
  JointVec G;
  G << 10, -20, 30, -40, 50, -60, 70;
  for (int i = 0; i < 5000; ++i) REQUIRE(r.step(G, 1e-3) == Status::Ok);
  for (int j = 0; j < kJoints; ++j) REQUIRE(r.state().q[j] == Approx(G[j] / 1e4).epsilon(1e-9));
}

TEST_CASE("Backward Euler matches its closed form for one step", "[dynamics][integrator]") {
  const RobotModel m = free_model(2.0, 3.0, 5.0);
  VirtualRobot r(m);
  JointVec q0 = JointVec::Constant(0.1);
  REQUIRE(r.reset(q0) == Status::Ok);
  const double dt = 0.01, G = 4.0;
  REQUIRE(r.step(JointVec::Constant(G), dt) == Status::Ok);
  // I (v - 0)/dt + β v + κ (q0 + dt v) = Γ  →  v = (Γ - κ q0) / (I/dt + β + κ dt)
  const double v = (G - 5.0 * 0.1) / (2.0 / dt + 3.0 + 5.0 * dt);
  REQUIRE(r.state().qd[0] == Approx(v).epsilon(1e-14));
  REQUIRE(r.state().q[0] == Approx(0.1 + dt * v).epsilon(1e-14));
}

TEST_CASE("Joint position limits: no motion past a limit, velocity into it zeroed", "[dynamics][limits]") {
  const RobotModel m = thesis_vm6083_model();
  VirtualRobot r(m);
  REQUIRE(r.reset(JointVec::Zero()) == Status::Ok);
  JointVec q = r.state().q;
  q[6] = 0.3;
  REQUIRE(r.reset(q) == Status::Ok);
  JointVec G = JointVec::Constant(50.0);
  for (int i = 0; i < 20000; ++i) {
    REQUIRE(r.step(G, 1e-3) == Status::Ok);
    for (int j = 0; j < kJoints; ++j) {
      REQUIRE(r.state().q[j] <= r.upper()[j]);
      REQUIRE(r.state().q[j] >= r.lower()[j]);
    }
  }
  for (int j = 0; j < kJoints; ++j) {
    REQUIRE(r.state().q[j] == r.upper()[j]);
    REQUIRE(r.state().qd[j] == 0.0);
  }
  REQUIRE(r.last_limits().position == 0x7f);
  // Pulling back out of the limit is allowed at once.
  REQUIRE(r.step(-G, 1e-3) == Status::Ok);
  REQUIRE(r.state().q[0] < r.upper()[0]);
}

TEST_CASE("Joint speed limits scale with the speed override (25 %, 50 %)", "[dynamics][limits]") {
  const RobotModel m = thesis_vm6083_model();
  for (double override_fraction : {0.25, 0.5, 1.0}) {
    VirtualRobot r(m);
    REQUIRE(r.set_speed_override(override_fraction) == Status::Ok);
    JointVec q;
    q << 0, 0, 0, 0, 0, 0, 0.3;
    REQUIRE(r.reset(q) == Status::Ok);
    for (int i = 0; i < 200; ++i) {
      REQUIRE(r.step(JointVec::Constant(1e4), 1e-3) == Status::Ok);
      for (int j = 0; j < kJoints; ++j)
        REQUIRE(std::abs(r.state().qd[j]) <= r.max_speed()[j] * override_fraction * (1 + 1e-15));
    }
    REQUIRE(r.state().qd[0] == Approx(m.joints[0].max_speed * override_fraction));
  }
  VirtualRobot r(m);
  REQUIRE(r.set_speed_override(0.0) == Status::InvalidArgument);
  REQUIRE(r.set_speed_override(1.5) == Status::InvalidArgument);
  REQUIRE(r.set_speed_override(std::nan("")) == Status::InvalidArgument);
}

TEST_CASE("Non-finite Γ, dt or state is refused and the state is held", "[dynamics][safety]") {
  const RobotModel m = thesis_vm6083_model();
  VirtualRobot r(m);
  JointVec q;
  q << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.2;
  REQUIRE(r.reset(q) == Status::Ok);
  REQUIRE(r.step(JointVec::Constant(1.0), 1e-3) == Status::Ok);
  const JointState before = r.state();
  JointVec bad = JointVec::Constant(1.0);
  bad[2] = std::nan("");
  REQUIRE(r.step(bad, 1e-3) == Status::NonFiniteInput);
  bad[2] = -std::numeric_limits<double>::infinity();
  REQUIRE(r.step(bad, 1e-3) == Status::NonFiniteInput);
  REQUIRE(r.step(JointVec::Constant(1.0), std::nan("")) == Status::NonFiniteInput);
  REQUIRE(r.step(JointVec::Constant(1.0), 0.0) == Status::InvalidArgument);
  REQUIRE(r.step(JointVec::Constant(1.0), -1e-3) == Status::InvalidArgument);
  // A finite but denormal dt makes I/dt and I·q̇/dt overflow: ∞/∞ = NaN inside the step.
  REQUIRE(r.step(JointVec::Constant(1.0), 1e-320) == Status::NonFiniteState);
  REQUIRE(r.state().q == before.q);
  REQUIRE(r.state().qd == before.qd);
  bad = q;
  bad[0] = std::numeric_limits<double>::infinity();
  REQUIRE(r.reset(bad) == Status::NonFiniteInput);
  REQUIRE(r.reseat(bad, true) == Status::NonFiniteInput);
  REQUIRE(r.state().q == before.q);
}

TEST_CASE("Determinism: identical inputs give bit-identical states over 10,000 steps", "[dynamics][determinism]") {
  const RobotModel m = thesis_vm6083_model();
  auto run = [&] {
    VirtualRobot r(m);
    JointVec q;
    q << 0, 0.1, 0.2, 0, 0, 0, 0.25;
    (void)r.reset(q);
    (void)r.set_speed_override(0.5);
    for (int i = 0; i < 10000; ++i) {
      JointVec G;
      for (int j = 0; j < kJoints; ++j) G[j] = std::sin(0.001 * i * (j + 1)) * (j + 1);
      (void)r.step(G, 1e-3);
    }
    return r.state();
  };
  const JointState a = run(), b = run();
  REQUIRE(std::memcmp(a.q.data(), b.q.data(), sizeof(double) * kJoints) == 0);
  REQUIRE(std::memcmp(a.qd.data(), b.qd.data(), sizeof(double) * kJoints) == 0);
}
