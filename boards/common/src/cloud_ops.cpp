#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "vf2/board/point_import.hpp"

namespace vf2::board {

Pose RigidTransform::pose() const {
  const Eigen::AngleAxisd rx(roll_rad, Vec3::UnitX());
  const Eigen::AngleAxisd ry(pitch_rad, Vec3::UnitY());
  const Eigen::AngleAxisd rz(yaw_rad, Vec3::UnitZ());
  Pose p;
  p.R = (rz * ry * rx).toRotationMatrix();
  p.p = translation_m;
  return p;
}

void transform_points(std::vector<MapPoint>& points, const Pose& base_from_scan) {
  for (MapPoint& q : points) q = base_from_scan.apply(q.cast<double>()).cast<float>();  // in double, stored as float
}

std::size_t crop_to_box(std::vector<MapPoint>& points, const CropBox& box) {
  const std::size_t before = points.size();
  std::erase_if(points, [&](const MapPoint& q) {
    const Vec3 p = q.cast<double>();
    return (p.array() < box.min.array()).any() || (p.array() > box.max.array()).any();
  });
  return before - points.size();
}

std::size_t crop_to_reach(std::vector<MapPoint>& points, const Vec3& centre, double radius_m) {
  const std::size_t before = points.size();
  const double r2 = radius_m * radius_m;
  std::erase_if(points, [&](const MapPoint& q) { return (q.cast<double>() - centre).squaredNorm() > r2; });
  return before - points.size();
}

namespace {
// Removes the entries whose point `drop` says, keeping points and classes parallel (order preserved).
template <typename Drop>
std::size_t erase_parallel(std::vector<MapPoint>& points, std::vector<field::MaterialClass>& classes, Drop drop) {
  if (classes.empty()) {
    const std::size_t before = points.size();
    std::erase_if(points, drop);
    return before - points.size();
  }
  if (classes.size() != points.size())
    throw std::invalid_argument(std::to_string(classes.size()) + " classes for " + std::to_string(points.size()) + " points");
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (drop(points[i])) continue;
    points[kept] = points[i];
    classes[kept] = classes[i];
    ++kept;
  }
  const std::size_t removed = points.size() - kept;
  points.resize(kept);
  classes.resize(kept);
  return removed;
}
}  // namespace

std::size_t crop_to_box(std::vector<MapPoint>& points, std::vector<field::MaterialClass>& classes, const CropBox& box) {
  return erase_parallel(points, classes, [&](const MapPoint& q) {
    const Vec3 p = q.cast<double>();
    return (p.array() < box.min.array()).any() || (p.array() > box.max.array()).any();
  });
}

std::size_t crop_to_reach(std::vector<MapPoint>& points, std::vector<field::MaterialClass>& classes, const Vec3& centre,
                          double radius_m) {
  const double r2 = radius_m * radius_m;
  return erase_parallel(points, classes, [&](const MapPoint& q) { return (q.cast<double>() - centre).squaredNorm() > r2; });
}

namespace {

using VoxelKey = std::array<std::int64_t, 3>;

VoxelKey voxel_of(const MapPoint& p, double edge_m) {
  constexpr double kLimit = 1099511627776.0;  // 2^40 voxels each way: far beyond any scene, far inside int64
  VoxelKey k{};
  for (int a = 0; a < 3; ++a) {
    const double cell = std::floor(static_cast<double>(p[a]) / edge_m);
    if (!(std::abs(cell) <= kLimit))
      throw std::invalid_argument("coordinate " + std::to_string(p[a]) + " m is too far from the origin for a " +
                                  std::to_string(edge_m) + " m voxel grid");
    k[static_cast<std::size_t>(a)] = static_cast<std::int64_t>(cell);
  }
  return k;
}

// Sort order (z, y, x) so that the output walks the scene in layers.
bool key_less(const VoxelKey& a, const VoxelKey& b) {
  if (a[2] != b[2]) return a[2] < b[2];
  if (a[1] != b[1]) return a[1] < b[1];
  return a[0] < b[0];
}

// Indices of `points` grouped by voxel: sorted by key, ties in input order.
std::vector<std::size_t> voxel_order(const std::vector<MapPoint>& points, double edge_m, std::vector<VoxelKey>& keys) {
  if (!(edge_m > 0.0) || !std::isfinite(edge_m)) throw std::invalid_argument("voxel edge must be a finite length > 0 m");
  keys.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keys[i] = voxel_of(points[i], edge_m);
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key_less(keys[a], keys[b]); });
  return order;
}

}  // namespace

std::vector<MapPoint> voxel_downsample(const std::vector<MapPoint>& points, double edge_m) {
  std::vector<VoxelKey> keys;
  const auto order = voxel_order(points, edge_m, keys);
  std::vector<MapPoint> out;
  std::size_t i = 0;
  while (i < order.size()) {
    Vec3 sum = Vec3::Zero();
    std::size_t n = 0;
    const VoxelKey& k = keys[order[i]];
    while (i < order.size() && keys[order[i]] == k) {
      sum += points[order[i]].cast<double>();
      ++n;
      ++i;
    }
    out.push_back((sum / static_cast<double>(n)).cast<float>());
  }
  return out;
}

std::vector<MapPoint> voxel_downsample(const std::vector<MapPoint>& points, std::vector<field::MaterialClass>& classes,
                                       double edge_m) {
  if (classes.size() != points.size())
    throw std::invalid_argument(std::to_string(classes.size()) + " classes for " + std::to_string(points.size()) + " points");
  std::vector<VoxelKey> keys;
  const auto order = voxel_order(points, edge_m, keys);
  std::vector<MapPoint> out;
  std::vector<field::MaterialClass> out_classes;
  std::size_t i = 0;
  while (i < order.size()) {
    Vec3 sum = Vec3::Zero();
    std::size_t n = 0;
    field::MaterialClass cls = field::MaterialClass::Unknown;
    const VoxelKey& k = keys[order[i]];
    while (i < order.size() && keys[order[i]] == k) {
      sum += points[order[i]].cast<double>();
      const field::MaterialClass c = classes[order[i]];
      if (field::material_priority(c) > field::material_priority(cls)) cls = c;
      ++n;
      ++i;
    }
    out.push_back((sum / static_cast<double>(n)).cast<float>());
    out_classes.push_back(cls);
  }
  classes = std::move(out_classes);
  return out;
}

CloudStats cloud_stats(const std::vector<MapPoint>& points, double voxel_edge_m) {
  CloudStats s;
  s.count = points.size();
  if (points.empty()) return s;
  s.min = points.front();
  s.max = points.front();
  for (const MapPoint& p : points) {
    s.min = s.min.cwiseMin(p);
    s.max = s.max.cwiseMax(p);
  }
  const Vec3 extent = (s.max - s.min).cast<double>();
  s.box_volume_m3 = extent.x() * extent.y() * extent.z();
  s.points_per_m3 = s.box_volume_m3 > 0.0 ? static_cast<double>(s.count) / s.box_volume_m3 : 0.0;
  std::vector<VoxelKey> keys;
  const auto order = voxel_order(points, voxel_edge_m, keys);
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t n = 0;
    const VoxelKey& k = keys[order[i]];
    while (i < order.size() && keys[order[i]] == k) {
      ++n;
      ++i;
    }
    ++s.occupied_voxels;
    s.max_points_per_voxel = std::max(s.max_points_per_voxel, n);
  }
  s.mean_points_per_voxel = static_cast<double>(s.count) / static_cast<double>(s.occupied_voxels);
  return s;
}

}  // namespace vf2::board
