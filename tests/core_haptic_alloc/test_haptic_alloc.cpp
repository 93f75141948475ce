// The haptic tick allocates nothing after init, and the same inputs give bit-identical outputs.
#include <catch2/catch.hpp>

#include <cstring>

#include "vf2/core/haptic/haptic_loop.hpp"
#include "vf2/core/haptic/human_factors.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/testing/allocation_counter.hpp"  // this executable's replaced global operator new counts

using namespace vf2;
using namespace vf2::haptic;
using vf2::testing::allocations_total;

namespace {
constexpr double kDt = 1e-3;

HapticLoopParams loop_params(DeviceKind kind) {
  HapticLoopParams p;
  p.device = kind;
  p.workspace.yaw_rad = kPi / 2;
  p.workspace.pitch_rad = kPi / 2;
  p.hfsc.path_width_m = 0.04;
  return p;
}

// A closed lockstep: operator → loop → damped end-effector → loop. Returns a checksum of every output
// bit so two runs can be compared exactly; counts allocations inside the tick loop.
struct Trace {
  std::uint64_t checksum = 0;
  std::uint64_t allocations = 0;
  double sigma = 0.0;
};

void mix(std::uint64_t& h, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  h ^= bits + 0x9E3779B97F4A7C15ULL + (h << 6U) + (h >> 2U);
}

Trace run(DeviceKind kind, std::uint64_t seed, int ticks) {
  HapticLoop loop(loop_params(kind));
  OperatorModelParams op_p;
  op_p.seed = seed;
  OperatorModel op(op_p);
  loop.place_cursor(op.path_point(0.0));
  Vec3 p_e = op.path_point(0.0), v_e = Vec3::Zero();
  Vec3 felt = Vec3::Zero();
  CircularTrackSigma sig(op_p.path.radius_m);
  Trace t;
  const std::uint64_t before = allocations_total();
  for (int i = 0; i < ticks; ++i) {
    OperatorInput oi{felt, loop.mapper().rotation(), loop.mapper().state().origin_world, loop.mapper().state().k_sc};
    const OperatorOutput oo = op.step(oi, kDt);
    DeviceSample ds;
    ds.position = oo.grip_device;
    ds.orientation = Eigen::AngleAxisd(0.1 * std::sin(i * 1e-3), Vec3::UnitX()).toRotationMatrix();
    ds.grip_button = (i / 3000) % 4 == 3;  // orientation mode now and then (3-DOF)
    if (i == 12345) ds.position.x() = std::nan("");  // a fault on the way
    RobotFeedback rf;
    rf.p_e1 = p_e;
    rf.p_e2 = p_e - Vec3{0.3, 0, 0};
    rf.p_e3 = p_e - Vec3{0.3, 0.05, 0};
    rf.v_e1 = v_e;
    const HapticLoopOutput ho = loop.step(ds, rf, kDt);
    felt = ho.wrench.force;
    v_e = ho.f_att[0] / 0.7;
    p_e += v_e * kDt;
    sig.add_point(p_e, op_p.path.centre_m, op.plane_normal(), v_e.norm(), op_p.path.width_m);
    for (int k = 0; k < 3; ++k) {
      mix(t.checksum, ho.wrench.force[k]);
      mix(t.checksum, ho.wrench.unrendered_moment[k]);
      mix(t.checksum, ho.mapping.cursor_world[k]);
      mix(t.checksum, oo.grip_device[k]);
    }
    mix(t.checksum, ho.mapping.k_sc);
    mix(t.checksum, static_cast<double>(ho.fault));
  }
  t.allocations = allocations_total() - before;
  t.sigma = sig.sigma();
  return t;
}
}  // namespace

TEST_CASE("the counting allocator sees allocations (self-test)", "[haptic][alloc]") {
  const std::uint64_t before = allocations_total();
  // volatile: the compiler may otherwise elide a new/delete pair (allowed since C++14)
  int* volatile p = new int(3);
  delete p;
  CHECK(allocations_total() == before + 1);
}

TEST_CASE("20,000 haptic ticks with the operator in the loop allocate nothing", "[haptic][alloc]") {
  for (DeviceKind kind : {DeviceKind::ThreeDof, DeviceKind::SixDofForce3, DeviceKind::SixDofForce6}) {
    const Trace t = run(kind, 5, 20000);
    INFO("device kind " << static_cast<int>(kind));
    CHECK(t.allocations == 0);
  }
}

TEST_CASE("same seed and inputs → bit-identical outputs — another seed differs", "[haptic][determinism]") {
  const Trace a = run(DeviceKind::ThreeDof, 9, 15000);
  const Trace b = run(DeviceKind::ThreeDof, 9, 15000);
  const Trace c = run(DeviceKind::ThreeDof, 10, 15000);
  CHECK(a.checksum == b.checksum);
  CHECK(a.sigma == b.sigma);
  CHECK(a.checksum != c.checksum);
  const Trace d = run(DeviceKind::SixDofForce3, 9, 15000);
  const Trace e = run(DeviceKind::SixDofForce3, 9, 15000);
  CHECK(d.checksum == e.checksum);
}
