// Counts every allocation (the executable's replaced global operator new, vf2/testing/
// allocation_counter.hpp), then runs the controller.
#include <catch2/catch.hpp>

#include "vf2/core/controller.hpp"
#include "vf2/core/field/map_exchange.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/testing/allocation_counter.hpp"

namespace {
int* volatile g_escape = nullptr;
}

using namespace vf2;
using vf2::testing::allocations_total;

TEST_CASE("field alloc: the counter counts (self-check)") {
  const std::uint64_t before = allocations_total();
  g_escape = new int(3);  // stored in a volatile global: the compiler may not elide it
  delete g_escape;
  CHECK(allocations_total() == before + 1);
}

TEST_CASE("field alloc: no allocation in 12,000 controller ticks, every method and target mode") {
  field::MapConfig mc;
  mc.bounds_min = Vec3(-2.5, -2.5, -1.0);
  mc.bounds_max = Vec3(2.5, 2.5, 2.5);
  mc.max_points = scene::kThesisCloudPoints;
  field::MapExchange exchange(std::make_unique<field::OccupancyMap>(mc));
  {
    const auto cloud = scene::default_bridge_cloud();
    // Load happens before the control loop (init), through a non-const handle.
    auto next = std::make_unique<field::OccupancyMap>(mc);
    REQUIRE(next->load(cloud).status == Status::Ok);
    REQUIRE(exchange.publish(next));
    REQUIRE(exchange.try_reclaim());
  }
  ControllerConfig ours;
  ControllerConfig thesis;
  thesis.nearest = NearestMethod::Thesis;
  ControllerConfig ellipsoid;
  ellipsoid.capsules.capsules[3].shape = field::FieldShape::Ellipsoid;
  ellipsoid.capsules.capsules[3].k_p = 1.2 + 2.0 * 0.07 / 0.17;  // configured, covering the elbow (L 170, r 70 mm)
  ellipsoid.vf2.er.mode = field::ErMode::JointVelocity;
  Controller c1(ours), c2(thesis), c3(ellipsoid);
  StepInput in;
  in.targets.direction = Vec3::UnitX();
  const std::uint64_t before = allocations_total();
  for (int k = 0; k < 12'000; ++k) {
    in.targets.mode = static_cast<TargetMode>(k / 3000);
    in.targets.point = Vec3(1.0, 0.3 * std::sin(k * 0.001), 1.1);
    const field::OccupancyMap* map = exchange.begin_tick();
    (void)c1.step(in, map);
    (void)c2.step(in, map);
    (void)c3.step(in, map);
    exchange.end_tick();
  }
  const std::uint64_t after = allocations_total();
  CHECK(after - before == 0);
  CHECK(c1.output().status == Status::Ok);
}
