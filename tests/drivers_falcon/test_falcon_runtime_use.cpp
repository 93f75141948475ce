// FalconDevice as the runtime uses it: only through hal::HapticDevice, deterministic under the
// lockstep clock, and without heap allocation in read()/write().
#include "falcon_rig.hpp"
#include "vf2/testing/allocation_counter.hpp"

using namespace falcon_test;
using vf2::Vec3;
using vf2::hal::HapticCommand;
using vf2::hal::HapticDevice;
using vf2::hal::HapticResult;
using vf2::hal::HapticSample;
using vf2::testing::count_allocations;  // the executable's replaced global operator new counts

namespace {
// A scripted session: circles in the x–y plane with a spring force toward the origin, with sparse
// faults (fixed seed); returns every sample the runtime saw.
std::vector<HapticSample> session() {
  Rig rig(true);
  REQUIRE(rig.configure() == HapticResult::Ok);
  HapticDevice& dev = *rig.dev;  // the runtime's view
  REQUIRE(dev.activate(rig.now) == HapticResult::Ok);
  rig.home();
  rig.mock.faults().corrupt_probability = 0.0005;
  rig.mock.faults().drop_probability = 0.0005;
  std::vector<HapticSample> seen;
  seen.reserve(1000);
  HapticSample s;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    REQUIRE(rig.mock.set_grip_position(Vec3(0.02 * std::cos(6.0 * t), 0.02 * std::sin(6.0 * t), 0.01)));
    REQUIRE(dev.read(rig.now, s) == HapticResult::Ok);
    seen.push_back(s);
    REQUIRE(dev.write(rig.now, HapticCommand{-100.0 * s.position_m, Vec3::Zero()}) == HapticResult::Ok);
    rig.mock.step(rig.now);
    rig.now += kMs;
  }
  return seen;
}
}  // namespace

TEST_CASE("Same inputs, same lockstep clock: bit-identical samples", "[falcon][runtime]") {
  const auto a = session();  // the mock's fault generator has a fixed default seed
  const auto b = session();
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("tick " << k);
    REQUIRE(a[k].position_m == b[k].position_m);  // exact, not approximate
    REQUIRE(a[k].velocity_mps == b[k].velocity_mps);
    REQUIRE(a[k].fresh == b[k].fresh);
    REQUIRE(a[k].health.bad_packets == b[k].health.bad_packets);
  }
}

TEST_CASE("read() and write() do not allocate, also with faults and a loss", "[falcon][runtime]") {
  Rig rig(true);
  REQUIRE(rig.configure() == HapticResult::Ok);
  HapticDevice& dev = *rig.dev;
  REQUIRE(dev.activate(rig.now) == HapticResult::Ok);
  rig.home();
  rig.mock.faults().corrupt_probability = 0.001;
  HapticSample s;
  std::uint64_t allocs = 0;
  for (int k = 0; k < 3000; ++k) {
    allocs += count_allocations([&] {
      (void)dev.read(rig.now, s);
      (void)dev.write(rig.now, HapticCommand{Vec3(0.5, -0.5, 1.0), Vec3::Zero()});
    });
    rig.mock.step(rig.now);
    rig.now += kMs;
  }
  REQUIRE(allocs == 0);
  REQUIRE(s.health.packets_received > 2900);
  // The counter does count (an explicit call cannot be elided).
  REQUIRE(count_allocations([] { ::operator delete(::operator new(16)); }) == 1);
}
