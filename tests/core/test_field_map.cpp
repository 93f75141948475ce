// Occupancy voxel grid (4.37)–(4.39): capacity, bounds, and the exactness of our nearest-point query
// against brute force (same point, same distance) on random clouds and poses.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <random>
#include <thread>
#include <vector>

#include "vf2/core/field/map_exchange.hpp"
#include "vf2/core/field/occupancy_map.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

using vf2::MapPoint;
using vf2::Vec3;
using namespace vf2::field;

namespace {
MapConfig small_config(std::size_t max_points) {
  MapConfig c;
  c.bounds_min = Vec3(-2, -2, -1);
  c.bounds_max = Vec3(2, 2, 2.5);
  c.voxel_size = 0.1;
  c.max_points = max_points;
  c.max_voxels = 1'000'000;
  c.max_query_extent = 1.6;
  return c;
}
std::vector<MapPoint> random_cloud(std::mt19937_64& rng, std::size_t n, int kind) {
  std::uniform_real_distribution<float> u(-1.8f, 1.8f);
  std::vector<MapPoint> pts;
  pts.reserve(n);
  if (kind == 0) {  // uniform volume
    for (std::size_t i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng) * 0.9f + 0.7f);
  } else if (kind == 1) {  // clustered planes, with duplicates (ties)
    for (std::size_t i = 0; i < n; ++i) {
      const float a = u(rng), b = u(rng);
      pts.emplace_back(a, b, (i % 3 == 0) ? 1.5f : 0.2f);
      if (i % 50 == 0) pts.push_back(pts.back());
    }
  } else {  // the bridge scene
    pts = vf2::scene::default_bridge_cloud(n, rng());
  }
  return pts;
}
}  // namespace

TEST_CASE("field map: voxel index of (4.39) and bucketing") {
  OccupancyMap map(small_config(100));
  std::array<std::int64_t, 3> g{};
  REQUIRE(map.voxel_of(Vec3(-2.0, -2.0, -1.0), g));
  CHECK(g == std::array<std::int64_t, 3>{0, 0, 0});
  REQUIRE(map.voxel_of(Vec3(0.05, -0.05, 0.0), g));  // floor((0.05+2)/0.1) = 20, floor(19.5)=19, floor(10)=10
  CHECK(g == std::array<std::int64_t, 3>{20, 19, 10});
  CHECK_FALSE(map.voxel_of(Vec3(2.0, 0, 0), g));  // upper bound is exclusive
  std::vector<MapPoint> pts{{0.01f, 0.01f, 0.01f}, {0.02f, 0.03f, 0.04f}, {0.5f, 0.5f, 0.5f}};
  const auto rep = map.load(pts);
  REQUIRE(rep.status == vf2::Status::Ok);
  REQUIRE(map.voxel_of(Vec3(0.01, 0.01, 0.01), g));
  CHECK(map.voxel_points(g).size() == 2);
  CHECK(map.occupied_voxels() == 2);
  CHECK(map.max_points_per_voxel() == 2);
}

TEST_CASE("field map: a cloud over capacity is refused with the numbers, outside points are counted") {
  OccupancyMap map(small_config(10));
  std::vector<MapPoint> big(11, MapPoint(0, 0, 0));
  auto rep = map.load(big);
  CHECK(rep.status == vf2::Status::CapacityExceeded);
  CHECK(rep.message.find("11") != std::string::npos);
  CHECK(rep.message.find("10") != std::string::npos);
  CHECK(map.size() == 0);
  std::vector<MapPoint> some{{0, 0, 0}, {5, 0, 0}, {0, -3, 0}, {std::nanf(""), 0, 0}, {0.1f, 0.1f, 0.1f}};
  rep = map.load(some);
  CHECK(rep.status == vf2::Status::Ok);
  CHECK(rep.accepted == 2);
  CHECK(rep.outside == 2);
  CHECK(rep.non_finite == 1);
  CHECK(map.size() == 2);
}

TEST_CASE("field map: inconsistent configuration is refused at init") {
  auto c = small_config(10);
  c.voxel_size = 0.0;
  CHECK_THROWS_AS(OccupancyMap(c), std::invalid_argument);
  c = small_config(10);
  c.max_voxels = 1000;  // the bounds need 40·40·35 = 56,000
  CHECK_THROWS_WITH(OccupancyMap(c), Catch::Contains("56000"));
}

TEST_CASE("field map: nearest equals brute force on 500 random poses and clouds (same point, 1e-9 m)") {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  std::uniform_real_distribution<double> rad(0.02, 0.5);
  OccupancyMap map(small_config(30'000));
  std::size_t found = 0;
  for (int cloud = 0; cloud < 25; ++cloud) {
    const auto pts = random_cloud(rng, 2000 + static_cast<std::size_t>(cloud) * 900, cloud % 3);
    REQUIRE(map.load(pts).status == vf2::Status::Ok);
    for (int pose = 0; pose < 20; ++pose) {
      const Vec3 a(u(rng), u(rng), u(rng) + 0.5);
      Vec3 b = a + Vec3(u(rng), u(rng), u(rng)) * 0.4;
      if (pose % 9 == 0) b = a;  // degenerate segment = sphere
      const double r = rad(rng);
      const auto ours = map.nearest(a, b, r);
      const auto ref = map.nearest_brute_force(a, b, r);
      REQUIRE(ours.found == ref.found);
      if (ref.found) {
        ++found;
        CHECK(ours.index == ref.index);
        CHECK(ours.point == ref.point);
        CHECK(std::abs(ours.distance - ref.distance) <= 1e-9);
        CHECK(ours.distance <= r);
      }
      // The visit bound known at load holds (extent of every query here ≤ 0.8 + 1.0 < 1.6).
      CHECK(ours.visited <= map.max_points_per_query());
      // Ellipsoid metric (3.41)/(3.42), exact as well.
      if ((b - a).norm() > 0.05) {
        const double max_sum = (1.05 + 0.5) * (b - a).norm();
        const auto e = map.nearest_ellipsoid(a, b, max_sum);
        const auto eref = map.nearest_ellipsoid_brute_force(a, b, max_sum);
        REQUIRE(e.found == eref.found);
        if (eref.found) {
          CHECK(e.index == eref.index);
          CHECK(std::abs(e.distance - eref.distance) <= 1e-9);
        }
      }
    }
  }
  CHECK(found > 200);  // most queries do find a point: the test is not vacuous
}

TEST_CASE("field map: the window bound for a query extent, from the prefix sums kept since load") {
  OccupancyMap map(small_config(100));
  CHECK(map.max_points_in_window(1.0) == 0);  // nothing loaded
  // Voxel centres: x = −2 + (i + 0.5)·0.1. 5 points in voxel x = 20, 3 in x = 22, 7 in x = 30 (same y, z).
  auto at = [](int i) { return MapPoint(static_cast<float>(-2.0 + (i + 0.5) * 0.1), 0.05f, 0.05f); };
  std::vector<MapPoint> pts;
  for (int k = 0; k < 5; ++k) pts.push_back(at(20));
  for (int k = 0; k < 3; ++k) pts.push_back(at(22));
  for (int k = 0; k < 7; ++k) pts.push_back(at(30));
  REQUIRE(map.load(pts).status == vf2::Status::Ok);
  CHECK(map.max_points_in_window(0.05) == 7);   // w = ⌈0.5⌉ + 1 = 2: one voxel's 7
  CHECK(map.max_points_in_window(0.15) == 8);   // w = 3 covers x = 20..22
  CHECK(map.max_points_in_window(1.0) == 15);   // w = 11 covers x = 20..30
  CHECK(map.max_points_in_window(1.6) == map.max_points_per_query());
  CHECK(map.max_points_in_window(1.7) == 15);   // beyond max_query_extent: the whole cloud
  CHECK(map.max_points_in_window(std::nan("")) == 15);
  // A refused load leaves the map empty, and the bound with it.
  std::vector<MapPoint> big(101, MapPoint(0, 0, 0));
  REQUIRE(map.load(big).status == vf2::Status::CapacityExceeded);
  CHECK(map.max_points_in_window(1.0) == 0);
}

TEST_CASE("field map: the window bound restricted to the windows that meet a region") {
  OccupancyMap map(small_config(100));
  auto at = [](int i) { return MapPoint(static_cast<float>(-2.0 + (i + 0.5) * 0.1), 0.05f, 0.05f); };
  std::vector<MapPoint> pts;
  for (int k = 0; k < 5; ++k) pts.push_back(at(20));
  for (int k = 0; k < 3; ++k) pts.push_back(at(22));
  for (int k = 0; k < 7; ++k) pts.push_back(at(30));
  REQUIRE(map.load(pts).status == vf2::Status::Ok);
  const auto& mc = map.config();
  // The whole grid as the region: the unrestricted bound.
  CHECK(map.max_points_in_window(0.15, mc.bounds_min, mc.bounds_max) == map.max_points_in_window(0.15));
  CHECK(map.max_points_in_window(1.0, mc.bounds_min, mc.bounds_max) == 15);
  // w = 3 voxels. A region around voxel 20 (x ∈ [0.02, 0.08]): its range is voxels 19..21 (one voxel of
  // margin), and only a window's voxels in that range count: voxel 22 is outside, so 5 (the whole grid's
  // windows give 8, voxels 20..22). The region of voxel 30 alone: 7.
  const Vec3 lo20(-2.0 + 2.02, 0.0, 0.0), hi20(-2.0 + 2.08, 0.1, 0.1);
  CHECK(map.max_points_in_window(0.15, lo20, hi20) == 5);
  CHECK(map.max_points_in_window(0.15, lo20, Vec3(-2.0 + 2.18, 0.1, 0.1)) == 8);  // up to voxel 22 (21 + 1)
  const Vec3 lo30(-2.0 + 3.02, 0.0, 0.0), hi30(-2.0 + 3.08, 0.1, 0.1);
  CHECK(map.max_points_in_window(0.15, lo30, hi30) == 7);
  // Far from every point (voxels 40..45, windows up to voxel 47): nothing; outside the grid: nothing.
  CHECK(map.max_points_in_window(0.15, Vec3(-2.0 + 4.02, 0.0, 0.0), Vec3(-2.0 + 4.55, 0.1, 0.1)) == 0);
  CHECK(map.max_points_in_window(0.15, Vec3(50, 50, 50), Vec3(51, 51, 51)) == 0);
  // The region of voxel 32 (range 31..33): voxel 30 lies outside, nothing; voxel 31's region reaches it.
  CHECK(map.max_points_in_window(0.15, Vec3(-2.0 + 3.22, 0.0, 0.0), Vec3(-2.0 + 3.28, 0.1, 0.1)) == 0);
  CHECK(map.max_points_in_window(0.15, Vec3(-2.0 + 3.12, 0.0, 0.0), Vec3(-2.0 + 3.18, 0.1, 0.1)) == 7);
  // Not finite, or beyond max_query_extent: the whole cloud.
  CHECK(map.max_points_in_window(0.15, Vec3(std::nan(""), 0, 0), hi30) == 15);
  CHECK(map.max_points_in_window(1.7, lo30, hi30) == 15);
}

TEST_CASE("field map: every query inside a region visits at most that region's window bound") {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  OccupancyMap map(small_config(60'000));
  REQUIRE(map.load(vf2::scene::default_bridge_cloud(60'000, 4)).status == vf2::Status::Ok);
  const Vec3 lo(0.6, -0.6, 0.4), hi(1.5, 0.6, 1.5);  // around the I-beam web (x = 1.23)
  const double L = 0.3, r = 0.3, extent = L + 2.0 * r;
  const std::size_t bound = map.max_points_in_window(extent, lo, hi);
  CHECK(bound <= map.max_points_in_window(extent));
  int near_bound = 0;
  for (int k = 0; k < 3000; ++k) {
    // Segments of length L whose box grown by r stays inside [lo, hi].
    const Vec3 dir = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    const Vec3 half = 0.5 * L * dir.cwiseAbs() + Vec3::Constant(r);
    const Vec3 m = (lo + half).array() + (hi - lo - 2.0 * half).array() * Vec3(u(rng), u(rng), u(rng)).array();
    const auto ours = map.nearest(m - 0.5 * L * dir, m + 0.5 * L * dir, r);
    CHECK(ours.visited <= bound);
    // Negative control: the bound of the region's one-voxel windows is exceeded, so the check can fail.
    if (ours.visited > map.max_points_in_window(0.0, lo, hi)) ++near_bound;
  }
  CHECK(near_bound > 0);
}

TEST_CASE("field map: a query whose grown box holds no point answers without any traversal") {
  OccupancyMap map(small_config(100));
  // The hierarchy's root box spans x ∈ [0, 1.5], so it contains the segment at x = 1: without the
  // empty-box test the traversal would visit at least the root.
  const std::vector<MapPoint> pts{{0.0f, 0.0f, 0.5f}, {0.0f, 0.01f, 0.5f}, {1.5f, 0.0f, 0.5f}};
  REQUIRE(map.load(pts).status == vf2::Status::Ok);
  const Vec3 a(1.0, -0.1, 0.5), b(1.0, 0.1, 0.5);  // 1.0 m and 0.5 m from the points
  const auto far = map.nearest(a, b, 0.3);          // box x ∈ [0.7, 1.3]: no point in its voxels (± one)
  CHECK_FALSE(far.found);
  CHECK(far.nodes == 0);
  CHECK(far.visited == 0);
  const auto near = map.nearest(a, b, 0.45);  // box reaches the voxel of x = 1.5: traversed, nothing within 0.45
  CHECK_FALSE(near.found);
  CHECK(near.nodes > 0);
  const auto reach = map.nearest(a, b, 0.55);
  const auto ref = map.nearest_brute_force(a, b, 0.55);
  REQUIRE(reach.found);
  REQUIRE(ref.found);
  CHECK(reach.index == ref.index);
  CHECK(reach.distance == ref.distance);
}

TEST_CASE("field map: every query visits at most the window bound of its own extent (L + 2r)") {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  std::uniform_real_distribution<double> rad(0.02, 0.4);
  OccupancyMap map(small_config(60'000));
  REQUIRE(map.load(vf2::scene::default_bridge_cloud(60'000, 4)).status == vf2::Status::Ok);
  int queries = 0, beyond_one_voxel = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 a(u(rng), u(rng), u(rng) + 0.5);
    const Vec3 b = a + Vec3(u(rng), u(rng), u(rng)) * 0.25;
    const double r = rad(rng);
    const auto ours = map.nearest(a, b, r);
    const double extent = (b - a).norm() + 2.0 * r;
    CHECK(ours.visited <= map.max_points_in_window(extent));
    ++queries;
    // Negative control: the bound of a single voxel window (E = 0) is exceeded, so the check above can fail.
    if (ours.visited > map.max_points_in_window(0.0)) ++beyond_one_voxel;
  }
  CHECK(queries == 3000);
  CHECK(beyond_one_voxel > 0);
}

TEST_CASE("field map: the thesis voxel query equals brute force when the radius is ≤ one voxel") {
  // Any point within d_vx of the centre line lies in a neighbour (g2) of a crossed voxel (g1).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  OccupancyMap map(small_config(50'000));
  REQUIRE(map.load(vf2::scene::default_bridge_cloud(40'000, 9)).status == vf2::Status::Ok);
  int compared = 0, missed_beyond = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 a(u(rng), u(rng), u(rng) + 0.6);
    const Vec3 b = a + Vec3(u(rng), u(rng), u(rng)) * 0.3;
    const auto t = map.nearest_thesis(a, b, 0.1);
    const auto ref = map.nearest_brute_force(a, b, 0.1);
    REQUIRE(t.found == ref.found);
    if (ref.found) {
      ++compared;
      CHECK(t.index == ref.index);
    }
    // With a larger radius the baseline may miss points: never better than brute force.
    const auto t2 = map.nearest_thesis(a, b, 0.35);
    const auto ref2 = map.nearest_brute_force(a, b, 0.35);
    if (t2.found) CHECK(t2.distance >= ref2.distance);
    if (ref2.found && !t2.found) ++missed_beyond;
  }
  CHECK(compared > 20);
  INFO("thesis misses beyond one voxel: " << missed_beyond);
  CHECK(missed_beyond > 0);  // the baseline's known limitation is real on this scene
}

TEST_CASE("field map: load is deterministic (same cloud → same storage order and answers)") {
  const auto pts = vf2::scene::default_bridge_cloud(20'000, 3);
  OccupancyMap m1(small_config(20'000)), m2(small_config(20'000));
  REQUIRE(m1.load(pts).status == vf2::Status::Ok);
  REQUIRE(m2.load(pts).status == vf2::Status::Ok);
  REQUIRE(m1.size() == m2.size());
  for (std::size_t i = 0; i < m1.size(); ++i) REQUIRE(m1.points()[i] == m2.points()[i]);
  const auto r1 = m1.nearest(Vec3(0.8, 0, 1.2), Vec3(1.0, 0, 1.5), 0.4);
  const auto r2 = m2.nearest(Vec3(0.8, 0, 1.2), Vec3(1.0, 0, 1.5), 0.4);
  CHECK(r1.index == r2.index);
}

TEST_CASE("field map: swapping maps while a control thread ticks, the old map is freed off that thread") {
  auto make = [](float z) {
    auto m = std::make_unique<OccupancyMap>(small_config(1000));
    std::vector<MapPoint> pts(500, MapPoint(0.0f, 0.0f, z));
    (void)m->load(pts);
    return m;
  };
  MapExchange ex(make(1.0f));
  std::atomic<bool> stop{false};
  std::atomic<long> bad{0}, ticks{0};
  std::thread control([&] {
    while (!stop.load()) {
      const OccupancyMap* m = ex.begin_tick();
      const auto r = m->nearest(Vec3(0, 0, 0), Vec3(0, 0, 0), 10.0);
      // Every published map is consistent: 500 identical points at one height.
      if (!r.found || m->size() != 500 || r.point.z() < 0.5) ++bad;
      ex.end_tick();
      ++ticks;
    }
  });
  for (int k = 0; k < 50; ++k) {
    auto next = make(1.0f + 0.01f * static_cast<float>(k));
    while (!ex.publish(next)) std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  while (!ex.try_reclaim()) std::this_thread::sleep_for(std::chrono::microseconds(50));
  stop = true;
  control.join();
  CHECK(bad.load() == 0);
  CHECK(ticks.load() > 0);
  CHECK_FALSE(ex.reclaim_pending());
}

TEST_CASE("field map: exchange protocol, step by step (a tick in progress keeps the old map alive)") {
  auto make = [] {
    auto m = std::make_unique<OccupancyMap>(small_config(10));
    std::vector<MapPoint> pts(3, MapPoint(0.0f, 0.0f, 0.0f));
    (void)m->load(pts);
    return m;
  };
  auto first = make();
  const OccupancyMap* first_ptr = first.get();
  MapExchange ex(std::move(first));
  // A tick starts and takes the first map.
  const OccupancyMap* held = ex.begin_tick();
  CHECK(held == first_ptr);
  auto second = make();
  const OccupancyMap* second_ptr = second.get();
  REQUIRE(ex.publish(second));
  CHECK(second == nullptr);            // ownership moved into the exchange
  CHECK(ex.reclaim_pending());         // the tick in progress may still use the first map
  CHECK_FALSE(ex.try_reclaim());
  CHECK(held->size() == 3);            // still valid
  auto third = make();
  CHECK_FALSE(ex.publish(third));      // one retirement at a time: refused, `third` kept
  CHECK(third != nullptr);
  ex.end_tick();
  CHECK(ex.try_reclaim());             // the tick ended: the first map is freed here, off the tick
  CHECK_FALSE(ex.reclaim_pending());
  // The next tick sees the second map; with no tick running a publish frees the old map at once.
  CHECK(ex.begin_tick() == second_ptr);
  ex.end_tick();
  REQUIRE(ex.publish(third));
  CHECK_FALSE(ex.reclaim_pending());
}

// ---- the voxel gap field (issue #21) ----------------------------------------------------------------

TEST_CASE("field map: the voxel gap field, by hand (one point, then two)") {
  OccupancyMap map(small_config(10));
  // bounds (-2, -2, -1), 0.1 m voxels: (0.05, 0.05, 0.55) lies in voxel (20, 20, 15).
  REQUIRE(map.load(std::vector<MapPoint>{{0.05f, 0.05f, 0.55f}}).status == vf2::Status::Ok);
  // E = 1.6 m: ⌈0.8 / 0.1⌉ + 2 = 10 voxels, cap 10² = 100.
  REQUIRE(map.gap_cap_sq() == 100);
  CHECK(map.gap_sq({20, 20, 15}) == 0);   // its own voxel
  CHECK(map.gap_sq({21, 20, 15}) == 0);   // a face neighbour: the boxes touch
  CHECK(map.gap_sq({21, 21, 16}) == 0);   // a corner neighbour touches too
  CHECK(map.gap_sq({22, 20, 15}) == 1);   // one voxel between: (2 − 1)²
  CHECK(map.gap_sq({22, 22, 15}) == 2);   // 1² + 1²
  CHECK(map.gap_sq({23, 22, 15}) == 5);   // 2² + 1²
  CHECK(map.gap_sq({17, 20, 20}) == 4 + 16);
  CHECK(map.gap_sq({20, 20, 26}) == 100);  // 11 voxels up: 10² = the cap
  CHECK(map.gap_sq({0, 0, 0}) == 100);     // far: the cap
  CHECK(map.gap_sq({-1, 0, 0}) == 0);      // outside the grid: 0 (proves nothing)
  // A second point in voxel (24, 20, 15): the minimum of the two.
  REQUIRE(map.load(std::vector<MapPoint>{{0.05f, 0.05f, 0.55f}, {0.45f, 0.05f, 0.55f}}).status == vf2::Status::Ok);
  CHECK(map.gap_sq({22, 20, 15}) == 1);
  CHECK(map.gap_sq({23, 20, 15}) == 0);
  CHECK(map.gap_sq({27, 20, 15}) == 4);
  CHECK(map.gap_sq({17, 20, 15}) == 4);
}

TEST_CASE("field map: the voxel gap field equals a brute-force minimum over the occupied voxels") {
  std::mt19937_64 rng(2101);
  OccupancyMap map(small_config(400));
  for (int round = 0; round < 3; ++round) {
    std::vector<MapPoint> pts = random_cloud(rng, 60, round == 2 ? 1 : 0);
    if (round == 2) pts.resize(200);
    REQUIRE(map.load(pts).status == vf2::Status::Ok);
    const auto d = map.dims();
    std::vector<std::array<std::int64_t, 3>> occupied;
    for (std::int64_t z = 0; z < d[2]; ++z)
      for (std::int64_t y = 0; y < d[1]; ++y)
        for (std::int64_t x = 0; x < d[0]; ++x)
          if (!map.voxel_points({x, y, z}).empty()) occupied.push_back({x, y, z});
    REQUIRE(occupied.size() == map.occupied_voxels());
    const std::int64_t cap = map.gap_cap_sq();
    long mismatches = 0, below_cap = 0;
    for (std::int64_t z = 0; z < d[2]; ++z)
      for (std::int64_t y = 0; y < d[1]; ++y)
        for (std::int64_t x = 0; x < d[0]; ++x) {
          std::int64_t best = cap;
          for (const auto& u : occupied) {
            std::int64_t s = 0;
            for (int k = 0; k < 3; ++k) {
              const std::int64_t g = std::max<std::int64_t>(std::abs((k == 0 ? x : k == 1 ? y : z) - u[static_cast<std::size_t>(k)]) - 1, 0);
              s += g * g;
            }
            best = std::min(best, s);
          }
          below_cap += best < cap ? 1 : 0;
          if (static_cast<std::int64_t>(map.gap_sq({x, y, z})) != best) ++mismatches;
        }
    CHECK(mismatches == 0);
    CHECK(below_cap > 1000);  // the comparison is not only of capped voxels
  }
}

TEST_CASE("field map: nothing_within is proven only when brute force finds nothing, and then nothing is traversed") {
  std::mt19937_64 rng(2102);
  OccupancyMap map(small_config(30'000));
  REQUIRE(map.load(vf2::scene::default_bridge_cloud(30'000, 7)).status == vf2::Status::Ok);
  std::uniform_real_distribution<double> pos(-1.5, 1.8), dir(-1.0, 1.0), len(0.0, 0.5), rad(0.02, 0.4);
  long proven = 0, proven_near = 0, found = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 a(pos(rng), pos(rng), 0.3 + 0.4 * pos(rng));
    Vec3 u(dir(rng), dir(rng), dir(rng));
    if (u.norm() < 1e-3) u = Vec3::UnitX();
    const Vec3 b = a + u.normalized() * len(rng);
    const double r = rad(rng);
    const auto ref = map.nearest_brute_force(a, b, r);
    const auto ours = map.nearest(a, b, r);
    REQUIRE(ours.found == ref.found);
    if (ref.found) {
      ++found;
      CHECK(ours.index == ref.index);
      CHECK(ours.distance == ref.distance);
    }
    if (map.nothing_within(a, b, r)) {
      ++proven;
      CHECK_FALSE(ref.found);
      CHECK(ours.nodes == 0);
      CHECK(ours.visited == 0);
      // A surface within 0.25 m beyond the radius: the prefix-sum box test alone could not have said it.
      if (map.nearest_brute_force(a, b, r + 0.25).found) ++proven_near;
    }
  }
  CHECK(found > 300);
  CHECK(proven > 300);
  CHECK(proven_near > 100);
  // Negative controls: a point 1 mm inside the radius is never "proven" absent, and a segment leaving
  // the grid is not proven either.
  OccupancyMap one(small_config(10));
  REQUIRE(one.load(std::vector<MapPoint>{{0.0f, 0.0f, 0.5f}}).status == vf2::Status::Ok);
  for (double r : {0.05, 0.12, 0.3, 0.6}) {
    const Vec3 a(-0.2, r - 0.001, 0.5), b(0.2, r - 0.001, 0.5);
    CHECK_FALSE(one.nothing_within(a, b, r));
    CHECK(one.nearest(a, b, r).found);
  }
  // The same segment 0.599 m away with a radius of 0.25 m is proven (gap² 16 ≥ ((0.25 + 0.05)/0.1)² = 9).
  CHECK(one.nothing_within(Vec3(-0.2, 0.599, 0.5), Vec3(0.2, 0.599, 0.5), 0.25));
  CHECK_FALSE(one.nothing_within(Vec3(1.9, 1.0, 0.5), Vec3(2.3, 1.0, 0.5), 0.01));
}

TEST_CASE("field map: nothing_within also uses the neighbours of a sample's voxel, by hand") {
  OccupancyMap one(small_config(10));
  // The point in voxel (20, 20, 15); the axis at y = 0.395 runs through voxels (19..21, 23, 15), 0.95 of the
  // way across them in y, 0.345 m from the point. R = 0.2 m, 3 samples (σ/2 = 0.05 m): 2.5 voxels needed.
  REQUIRE(one.load(std::vector<MapPoint>{{0.05f, 0.05f, 0.55f}}).status == vf2::Status::Ok);
  const Vec3 a(-0.05, 0.395, 0.55), b(0.15, 0.395, 0.55);
  REQUIRE(one.gap_sq({20, 23, 15}) == 4);  // the samples' own voxels: √4 = 2 < 2.5, not enough alone
  REQUIRE(one.gap_sq({20, 24, 15}) == 9);  // the neighbour above: 3 − 0.05 (the sample's distance to it) > 2.5
  CHECK(one.nothing_within(a, b, 0.2));
  CHECK_FALSE(one.nearest_brute_force(a, b, 0.2).found);
  // 0.3 m needs 3.5 voxels: neither the own voxels nor their neighbours give it (the point is 0.345 m away).
  CHECK_FALSE(one.nothing_within(a, b, 0.3));
  CHECK(one.nearest_brute_force(a, b, 0.35).found);
}
