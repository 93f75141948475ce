// Replaces the global allocation functions with counting ones, then runs the controller.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "vf2/core/controller.hpp"
#include "vf2/core/field/map_exchange.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace {
std::atomic<long> g_allocations{0};
int* volatile g_escape = nullptr;
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace vf2;

TEST_CASE("field alloc: the counter counts (self-check)") {
  const long before = g_allocations.load();
  g_escape = new int(3);  // stored in a volatile global: the compiler may not elide it
  delete g_escape;
  CHECK(g_allocations.load() == before + 1);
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
  ellipsoid.capsules.capsules[3].k_p = 1.2;
  ellipsoid.vf2.er.mode = field::ErMode::JointVelocity;
  Controller c1(ours), c2(thesis), c3(ellipsoid);
  StepInput in;
  in.targets.direction = Vec3::UnitX();
  const long before = g_allocations.load();
  for (int k = 0; k < 12'000; ++k) {
    in.targets.mode = static_cast<TargetMode>(k / 3000);
    in.targets.point = Vec3(1.0, 0.3 * std::sin(k * 0.001), 1.1);
    const field::OccupancyMap* map = exchange.begin_tick();
    (void)c1.step(in, map);
    (void)c2.step(in, map);
    (void)c3.step(in, map);
    exchange.end_tick();
  }
  const long after = g_allocations.load();
  CHECK(after - before == 0);
  CHECK(c1.output().status == Status::Ok);
}
