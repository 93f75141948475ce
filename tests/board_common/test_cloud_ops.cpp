// Registration transform, cropping, voxel downsampling and statistics — against hand-worked values.
#include <catch2/catch.hpp>

#include <random>

#include "vf2/board/point_import.hpp"

using namespace vf2::board;
using vf2::MapPoint;
using vf2::Vec3;

TEST_CASE("rigid transform: R = Rz(yaw)·Ry(pitch)·Rx(roll), then translation") {
  SECTION("yaw 90°: x → y") {
    std::vector<MapPoint> p = {{1, 0, 0}};
    transform_points(p, RigidTransform{Vec3(10, 20, 30), 0, 0, vf2::kPi / 2}.pose());
    CHECK(p[0].isApprox(MapPoint(10, 21, 30), 1e-6f));
  }
  SECTION("roll 90°: y → z") {
    std::vector<MapPoint> p = {{0, 1, 0}};
    transform_points(p, RigidTransform{Vec3::Zero(), vf2::kPi / 2, 0, 0}.pose());
    CHECK(p[0].isApprox(MapPoint(0, 0, 1), 1e-6f));
  }
  SECTION("pitch 90°: z → x") {
    std::vector<MapPoint> p = {{0, 0, 1}};
    transform_points(p, RigidTransform{Vec3::Zero(), 0, vf2::kPi / 2, 0}.pose());
    CHECK(p[0].isApprox(MapPoint(1, 0, 0), 1e-6f));
  }
  SECTION("order: roll first, then yaw (about fixed axes)") {
    // (0,1,0) --roll 90°--> (0,0,1) --yaw 90°--> (0,0,1); yaw first would give (−1,0,0).
    std::vector<MapPoint> p = {{0, 1, 0}};
    transform_points(p, RigidTransform{Vec3::Zero(), vf2::kPi / 2, 0, vf2::kPi / 2}.pose());
    CHECK(p[0].isApprox(MapPoint(0, 0, 1), 1e-6f));
    // Hand-worked general case: roll 30°, pitch 45°, yaw 60° applied to (1, 2, 3).
    const double r = 30 * vf2::kDegToRad, pt = 45 * vf2::kDegToRad, y = 60 * vf2::kDegToRad;
    const Vec3 v(1, 2, 3);
    const Vec3 after_roll(v.x(), std::cos(r) * v.y() - std::sin(r) * v.z(), std::sin(r) * v.y() + std::cos(r) * v.z());
    const Vec3 after_pitch(std::cos(pt) * after_roll.x() + std::sin(pt) * after_roll.z(), after_roll.y(),
                           -std::sin(pt) * after_roll.x() + std::cos(pt) * after_roll.z());
    const Vec3 after_yaw(std::cos(y) * after_pitch.x() - std::sin(y) * after_pitch.y(),
                         std::sin(y) * after_pitch.x() + std::cos(y) * after_pitch.y(), after_pitch.z());
    std::vector<MapPoint> q = {v.cast<float>()};
    transform_points(q, RigidTransform{Vec3(0.5, 0, -1), r, pt, y}.pose());
    CHECK(q[0].isApprox((after_yaw + Vec3(0.5, 0, -1)).cast<float>(), 1e-6f));
  }
}

TEST_CASE("crop to a box (inclusive) and to the robot's reach") {
  std::vector<MapPoint> p = {{0, 0, 0}, {1, 1, 1}, {1.0001f, 0, 0}, {-1, 0, 0}, {0.5f, 0.5f, 0.5f}};
  std::vector<MapPoint> box = p;
  CHECK(crop_to_box(box, CropBox{Vec3(0, 0, 0), Vec3(1, 1, 1)}) == 2);
  CHECK(box == std::vector<MapPoint>{{0, 0, 0}, {1, 1, 1}, {0.5f, 0.5f, 0.5f}});
  std::vector<MapPoint> reach = p;
  // (1,1,1) is √3 away and (1.0001,0,0) just beyond; (−1,0,0) exactly on the sphere stays.
  CHECK(crop_to_reach(reach, Vec3(0, 0, 0), 1.0) == 2);
  CHECK(reach == std::vector<MapPoint>{{0, 0, 0}, {-1, 0, 0}, {0.5f, 0.5f, 0.5f}});
}

TEST_CASE("voxel downsampling: centroids per voxel, sorted by (z, y, x), deterministic") {
  // Edge 1 m, grid anchored at the origin: voxel of p = floor(p).
  const std::vector<MapPoint> p = {
      {0.2f, 0.2f, 0.2f}, {5.5f, 0.5f, 0.5f}, {0.4f, 0.6f, 0.8f},  // voxel (0,0,0): two points; (5,0,0) one
      {-0.5f, 0.5f, 0.5f},                                      // voxel (-1,0,0)
      {0.5f, 0.5f, 1.5f},                                       // voxel (0,0,1)
  };
  const auto out = voxel_downsample(p, 1.0);
  REQUIRE(out.size() == 4);
  CHECK(out[0] == MapPoint(-0.5f, 0.5f, 0.5f));                        // z 0, y 0, x −1
  CHECK(out[1].isApprox(MapPoint(0.3f, 0.4f, 0.5f), 1e-6f));          // centroid of the two
  CHECK(out[2] == MapPoint(5.5f, 0.5f, 0.5f));                         // z 0, y 0, x 5
  CHECK(out[3] == MapPoint(0.5f, 0.5f, 1.5f));                         // z 1
  // Same points in another order → the same bytes.
  std::vector<MapPoint> shuffled = p;
  std::mt19937 rng(7);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const auto again = voxel_downsample(shuffled, 1.0);
  REQUIRE(again.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) CHECK(again[i].isApprox(out[i], 1e-7f));
  CHECK(voxel_downsample(p, 1.0) == out);
  CHECK_THROWS_WITH(voxel_downsample(p, 0.0), "voxel edge must be a finite length > 0 m");
  CHECK_THROWS_AS(voxel_downsample({{1e30f, 0, 0}}, 1e-3), std::invalid_argument);
}

TEST_CASE("voxel downsampling bounds the density: at most one point per voxel") {
  std::vector<MapPoint> p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.f, 2.f);
  for (int i = 0; i < 20000; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  const auto out = voxel_downsample(p, 0.1);
  const CloudStats s = cloud_stats(out, 0.1);
  CHECK(s.max_points_per_voxel == 1);
  CHECK(s.occupied_voxels == out.size());
  CHECK(out.size() <= 40u * 40u * 40u);
}

TEST_CASE("cloud statistics") {
  const std::vector<MapPoint> p = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 0.5f}, {0.05f, 0.05f, 0.05f}};
  const CloudStats s = cloud_stats(p, 0.1);
  CHECK(s.count == 5);
  CHECK(s.min == MapPoint(0, 0, 0));
  CHECK(s.max == MapPoint(2, 1, 0.5f));
  CHECK(s.box_volume_m3 == Approx(1.0));
  CHECK(s.points_per_m3 == Approx(5.0));
  CHECK(s.occupied_voxels == 4);  // (0,0,0) holds two points
  CHECK(s.max_points_per_voxel == 2);
  CHECK(s.mean_points_per_voxel == Approx(1.25));
  CHECK(cloud_stats({}, 0.1).count == 0);
}
