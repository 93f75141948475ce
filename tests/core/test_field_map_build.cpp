// The grid build of OccupancyMap::load against a straightforward reference of its specification
// (occupancy_map.hpp, core/README-field.md): a stable counting sort of the finite, in-bounds points by
// voxel g = floor((p − bounds_min)/d_vx) of (4.39) in x-fastest voxel order, then inside every voxel the
// recursive median split (std::nth_element at count/2 along the longest side of the points' box, the
// first of equal sides, ties broken by x, y, z) down to leaves of ≤ leaf_size points. The reference is
// written the plain way (std::array voxel, one comparator with a run-time axis, Eigen boxes), as the
// build was before it was made fast; the fast build must store the points in exactly the same order
// (bit for bit) and make exactly as many hierarchy nodes, on seeded clouds with the awkward cases:
// duplicates, ties on one axis between different points, ±0, points on voxel faces, outside points, NaN/Inf.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "vf2/core/field/occupancy_map.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

using vf2::MapPoint;
using vf2::Vec3;
using namespace vf2::field;

namespace {

struct Reference {
  std::vector<MapPoint> points;  // storage order
  std::size_t nodes = 0;
  std::size_t outside = 0, non_finite = 0;
};

bool reference_voxel(const MapConfig& c, const std::array<std::int64_t, 3>& n, const MapPoint& p,
                     std::array<std::int64_t, 3>& g) {
  const Vec3 r = (p.cast<double>() - c.bounds_min) / c.voxel_size;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(r[k])) return false;
    const double f = std::floor(r[k]);
    if (f < 0.0 || f >= static_cast<double>(n[static_cast<std::size_t>(k)])) return false;
    g[static_cast<std::size_t>(k)] = static_cast<std::int64_t>(f);
  }
  return true;
}

void reference_split(MapPoint* pts, std::uint32_t count, std::uint32_t leaf, std::size_t& nodes) {
  ++nodes;
  MapPoint lo = pts[0], hi = pts[0];
  for (std::uint32_t i = 1; i < count; ++i) {
    lo = lo.cwiseMin(pts[i]);
    hi = hi.cwiseMax(pts[i]);
  }
  if (count <= leaf) return;
  const MapPoint ext = hi - lo;
  int axis = 0;
  if (ext[1] > ext[axis]) axis = 1;
  if (ext[2] > ext[axis]) axis = 2;
  const std::uint32_t half = count / 2;
  std::nth_element(pts, pts + half, pts + count, [axis](const MapPoint& x, const MapPoint& y) {
    if (x[axis] != y[axis]) return x[axis] < y[axis];
    if (x[0] != y[0]) return x[0] < y[0];
    if (x[1] != y[1]) return x[1] < y[1];
    return x[2] < y[2];
  });
  reference_split(pts, half, leaf, nodes);
  reference_split(pts + half, count - half, leaf, nodes);
}

Reference reference_build(const MapConfig& c, const std::array<std::int64_t, 3>& n, const std::vector<MapPoint>& cloud) {
  Reference ref;
  const auto cells = static_cast<std::size_t>(n[0] * n[1] * n[2]);
  std::vector<std::vector<MapPoint>> bucket(cells);
  for (const MapPoint& p : cloud) {
    if (!p.allFinite()) {
      ++ref.non_finite;
      continue;
    }
    std::array<std::int64_t, 3> g{};
    if (!reference_voxel(c, n, p, g)) {
      ++ref.outside;
      continue;
    }
    bucket[static_cast<std::size_t>(g[0] + n[0] * (g[1] + n[1] * g[2]))].push_back(p);
  }
  std::size_t occupied = 0;
  for (auto& b : bucket) {
    if (b.empty()) continue;
    ++occupied;
    reference_split(b.data(), static_cast<std::uint32_t>(b.size()), c.leaf_size, ref.nodes);
    ref.points.insert(ref.points.end(), b.begin(), b.end());
  }
  if (occupied > 0) ref.nodes += occupied - 1;  // the inner nodes over the occupied voxels (a binary tree)
  return ref;
}

bool same_bits(const std::vector<MapPoint>& a, std::span<const MapPoint> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (std::bit_cast<std::uint32_t>(a[i][k]) != std::bit_cast<std::uint32_t>(b[i][k])) return false;
  return true;
}

// A cloud with everything the build must get right: clusters denser than a leaf (deep splits), exact
// duplicates and ±0 (ties of the comparator), points exactly on voxel faces (floor of an integer r),
// points just outside the bounds and far outside (huge r), and non-finite points.
std::vector<MapPoint> awkward_cloud(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<MapPoint> pts;
  pts.reserve(n + n / 8);
  for (std::size_t i = 0; i < n; ++i) {
    switch (i % 9) {
      case 0: pts.emplace_back(u(rng) * 1.9f, u(rng) * 1.9f, u(rng) * 1.7f + 0.7f); break;     // spread
      case 1: pts.emplace_back(0.31f + 0.02f * u(rng), -0.52f + 0.02f * u(rng), 0.8f); break;  // dense, flat
      case 2: pts.push_back(pts.empty() ? MapPoint(0, 0, 0) : pts[i / 2]); break;               // duplicates
      case 3: pts.emplace_back(i % 16 == 3 ? -0.0f : 0.0f, 0.05f * u(rng), 0.0f); break;        // ±0
      case 4: {  // on voxel faces: multiples of 0.1 m from bounds_min (−2, −2, −1)
        const auto k = static_cast<float>(static_cast<int>(u(rng) * 15.0f));
        pts.emplace_back(-2.0f + 0.1f * k, 0.1f * k, -1.0f + 0.1f * (k + 15.0f));
        break;
      }
      case 5: pts.emplace_back(2.0f + 1e-6f * (1.0f + u(rng)), 0.0f, 0.0f); break;  // just outside in x
      case 6: pts.emplace_back(3e38f * u(rng), 0.5f, 0.5f); break;                   // far outside or inside
      case 7: {  // a lattice inside one voxel: ties on every axis between points that differ elsewhere
        std::uniform_int_distribution<int> q(0, 4);
        pts.emplace_back(0.51f + 0.02f * static_cast<float>(q(rng)), 0.61f + 0.02f * static_cast<float>(q(rng)),
                         1.01f + 0.02f * static_cast<float>(q(rng)));
        break;
      }
      default: {
        const float bad[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
        pts.emplace_back(u(rng), bad[i % 3], u(rng));
        break;
      }
    }
  }
  return pts;
}

MapConfig config_for(std::size_t max_points, std::uint32_t leaf) {
  MapConfig c;
  c.bounds_min = Vec3(-2, -2, -1);
  c.bounds_max = Vec3(2, 2, 2.5);
  c.voxel_size = 0.1;
  c.max_points = max_points;
  c.max_voxels = 1'000'000;
  c.leaf_size = leaf;
  return c;
}

void check_against_reference(const MapConfig& c, const std::vector<MapPoint>& cloud) {
  OccupancyMap map(c);
  const LoadReport rep = map.load(cloud);
  REQUIRE(rep.status == vf2::Status::Ok);
  const auto dims = map.dims();
  const Reference ref = reference_build(c, {dims[0], dims[1], dims[2]}, cloud);
  CHECK(rep.non_finite == ref.non_finite);
  CHECK(rep.outside == ref.outside);
  CHECK(rep.accepted == ref.points.size());
  CHECK(same_bits(ref.points, map.points()));
  CHECK(map.node_count() == ref.nodes);
}

}  // namespace

TEST_CASE("field map build: storage order and node count equal the reference on awkward seeded clouds") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    const std::vector<MapPoint> cloud = awkward_cloud(rng, 20'000);
    for (std::uint32_t leaf : {1u, 8u, 13u}) {
      INFO("seed " << seed << ", leaf_size " << leaf);
      check_against_reference(config_for(cloud.size(), leaf), cloud);
    }
  }
}

TEST_CASE("field map build: equals the reference on the bridge scene, and a reload gives the same bits") {
  const std::vector<MapPoint> cloud = vf2::scene::default_bridge_cloud(60'000, 7);
  MapConfig c;  // the board's default grid
  c.max_points = cloud.size();
  {
    INFO("default grid, bridge scene");
    check_against_reference(c, cloud);
  }
  // Loading into a map that already held another cloud (storage not cleared in between, and never
  // zero-filled at construction) gives the same storage as a fresh map.
  OccupancyMap fresh(c), reused(c);
  REQUIRE(fresh.load(cloud).status == vf2::Status::Ok);
  REQUIRE(reused.load(vf2::scene::default_bridge_cloud(50'000, 3)).status == vf2::Status::Ok);
  REQUIRE(reused.load(cloud).status == vf2::Status::Ok);
  CHECK(reused.node_count() == fresh.node_count());
  CHECK(reused.max_points_per_query() == fresh.max_points_per_query());
  CHECK(reused.occupied_voxels() == fresh.occupied_voxels());
  REQUIRE(reused.size() == fresh.size());
  CHECK(std::memcmp(reused.points().data(), fresh.points().data(), fresh.size() * sizeof(MapPoint)) == 0);
  for (int i = 0; i < 50; ++i) {
    const Vec3 a(-1.5 + 0.06 * i, -0.8 + 0.03 * i, 0.3 + 0.02 * i), b = a + Vec3(0.25, 0.1, -0.2);
    const NearestResult f = fresh.nearest(a, b, 0.5), r = reused.nearest(a, b, 0.5);
    CHECK(f.found == r.found);
    CHECK(f.index == r.index);
    CHECK(std::bit_cast<std::uint64_t>(f.distance) == std::bit_cast<std::uint64_t>(r.distance));
    CHECK(f.visited == r.visited);
    CHECK(f.nodes == r.nodes);
  }
}

TEST_CASE("field map build: voxel_of and the bucketing agree at faces and far outside") {
  MapConfig c = config_for(16, 8);
  OccupancyMap map(c);
  // On a face: r = 5 exactly → voxel 5 (floor), not 4; at bounds_max → outside; −0 offset → voxel 0.
  const std::vector<MapPoint> cloud = {MapPoint(-1.5f, -2.0f, -1.0f), MapPoint(2.0f, 0.0f, 0.0f),
                                       MapPoint(1e30f, 0.0f, 0.0f), MapPoint(-1e30f, 0.0f, 0.0f),
                                       MapPoint(-2.0f, -2.0f, -1.0f)};
  const LoadReport rep = map.load(cloud);
  REQUIRE(rep.status == vf2::Status::Ok);
  CHECK(rep.outside == 3);
  CHECK(rep.accepted == 2);
  std::array<std::int64_t, 3> g{};
  REQUIRE(map.voxel_of(Vec3(-1.5, -2.0, -1.0), g));
  CHECK(g == std::array<std::int64_t, 3>{5, 0, 0});
  CHECK(map.voxel_points({5, 0, 0}).size() == 1);
  CHECK(map.voxel_points({0, 0, 0}).size() == 1);
  CHECK_FALSE(map.voxel_of(Vec3(2.0, 0.0, 0.0), g));
}
