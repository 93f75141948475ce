#pragma once
// The obstacle map: an occupancy voxel grid (4.37)–(4.39) over the point cloud P_ob (3.36), statically
// sized, with three nearest-point queries:
//
//  * nearest_brute_force — every point (the thesis without an index; the reference of the tests);
//  * nearest_thesis      — the thesis's index (§4.4.3): the voxels the link centre line crosses (g1) and
//                          their 26 neighbours (g2), every point in them. Approximate (misses points more
//                          than one voxel away from the line) and kept only as a baseline;
//  * nearest             — ours: the EXACT nearest point within the influence radius (identical to brute
//                          force: same point, same distance bits), by branch and bound over a bounding-box
//                          hierarchy built inside the voxel buckets (see README-field.md).
//
// Storage. Capacity (points, voxels of the dense grid, hierarchy nodes) is fixed when the map is
// constructed (from MapConfig) and allocated once there; `load` never allocates. Points are stored as
// MapPoint (float, 12 B) bucketed by voxel: voxel g's points are the contiguous range
// [voxel_begin[g], voxel_begin[g+1]) in x-fastest voxel order, and inside a voxel they are further ordered
// by the hierarchy's median splits, so a leaf of the hierarchy is ≤ leaf_size consecutive points.
//
// Visit bound. A leaf is visited only if its box is within the query radius of the segment's bounding
// box, and every leaf box lies inside its voxel, so a query of a segment whose bounding box expanded by
// its radius fits in an extent E visits only points of the voxels of one (⌈E/h⌉+1)³ window. At load the
// largest point count of any such window is computed exactly (3-D prefix sums over the voxel counts):
// `max_points_per_query()`. That is the bound, known once the map is loaded, before the control loop
// uses it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "vf2/core/types.hpp"

namespace vf2::field {

struct MapConfig {
  Vec3 bounds_min = Vec3(-3.0, -3.0, -1.0);  // m, base frame
  Vec3 bounds_max = Vec3(3.0, 3.0, 3.0);
  double voxel_size = 0.1;                   // m, d_vx of (4.39); the thesis used 100 mm
  std::size_t max_points = 200'000;          // capacity of P_ob
  std::size_t max_voxels = 4'000'000;        // capacity of the dense voxel grid (nx·ny·nz)
  std::uint32_t leaf_size = 8;               // points per hierarchy leaf
  double max_query_extent = 1.6;             // m, the largest (segment bounding box + 2·radius) side queried
};

struct LoadReport {
  Status status = Status::Ok;
  std::size_t requested = 0;   // points offered
  std::size_t accepted = 0;    // points stored (inside the bounds)
  std::size_t outside = 0;     // points outside the grid's bounds (dropped, counted)
  std::size_t non_finite = 0;  // NaN/Inf points (dropped, counted)
  std::size_t capacity = 0;    // max_points
  std::string message;         // human-readable, with the numbers
};

struct NearestResult {
  bool found = false;            // a point within the radius exists
  std::uint32_t index = 0;       // index of the point in points()
  Vec3 point = Vec3::Zero();     // the obstacle point p_obs
  double distance = 0.0;         // ds of (3.50), or Cx·L for the ellipsoid metric
  std::uint32_t visited = 0;     // points whose distance was evaluated
  std::uint32_t nodes = 0;       // hierarchy nodes visited (ours)
};

inline constexpr std::uint32_t kNoHint = ~std::uint32_t{0};

class OccupancyMap {
 public:
  // Allocates all storage for `config`. Throws std::invalid_argument (init time only) when the config
  // is inconsistent (non-positive voxel, empty bounds, grid larger than max_voxels, ...).
  explicit OccupancyMap(const MapConfig& config);
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;
  ~OccupancyMap();

  // Replaces the content with `cloud` (off the control thread; no allocation). A cloud with more
  // points than max_points is refused as a whole (status CapacityExceeded, map left empty); points
  // outside the bounds or non-finite are dropped and counted.
  LoadReport load(std::span<const MapPoint> cloud);

  // Ours: exact nearest point to segment [a, b] with distance ≤ radius. `hint` (optional) is the index
  // of a point likely to be near (last tick's answer): it only speeds the search up, the answer is the
  // same with any hint.
  [[nodiscard]] NearestResult nearest(const Vec3& a, const Vec3& b, double radius,
                                      std::uint32_t hint = kNoHint) const;
  // Ellipsoid metric of (3.41)/(3.42): minimises ‖p − a‖ + ‖p − b‖ over points with sum ≤ max_sum.
  [[nodiscard]] NearestResult nearest_ellipsoid(const Vec3& a, const Vec3& b, double max_sum,
                                                std::uint32_t hint = kNoHint) const;
  // References.
  [[nodiscard]] NearestResult nearest_brute_force(const Vec3& a, const Vec3& b, double radius) const;
  [[nodiscard]] NearestResult nearest_ellipsoid_brute_force(const Vec3& a, const Vec3& b, double max_sum) const;
  // The thesis's voxel index (approximate baseline).
  [[nodiscard]] NearestResult nearest_thesis(const Vec3& a, const Vec3& b, double radius) const;

  [[nodiscard]] std::span<const MapPoint> points() const { return {points_.get(), size_}; }
  [[nodiscard]] std::size_t size() const { return size_; }
  // Incremented by every load: lets a user of hints notice that the content changed.
  [[nodiscard]] std::uint64_t generation() const { return generation_; }
  [[nodiscard]] const MapConfig& config() const { return config_; }
  [[nodiscard]] std::array<std::int64_t, 3> dims() const { return {nx_, ny_, nz_}; }
  [[nodiscard]] std::size_t occupied_voxels() const { return occupied_; }
  [[nodiscard]] std::size_t node_count() const { return node_count_; }
  [[nodiscard]] std::size_t max_points_per_query() const { return max_points_per_query_; }
  // The same bound for queries of a smaller extent E ≤ max_query_extent (one capsule's axis length + 2 ×
  // its influence radius): the largest point count of any w×w×w voxel window, w = ⌈E/d_vx⌉ + 1, from the
  // prefix sums kept since the last load. Init-time use (O(voxels)); E > max_query_extent gives size().
  [[nodiscard]] std::size_t max_points_in_window(double extent) const;
  // The same, over only the windows that meet the box [lo, hi] (world): the bound of a query whose
  // segment's bounding box grown by its radius lies inside [lo, hi] (e.g. the region a capsule can reach).
  // A box outside the grid gives 0 (no point is stored there); non-finite corners give size().
  [[nodiscard]] std::size_t max_points_in_window(double extent, const Vec3& lo, const Vec3& hi) const;
  [[nodiscard]] std::size_t max_points_per_voxel() const { return max_points_per_voxel_; }
  // The voxel gap field (issue #21): for voxel g, the smallest squared gap, in voxels, between g's box and
  // the box of any occupied voxel, Σ_k max(|Δ_k| − 1, 0)², capped at gap_cap_sq() (a voxel farther from
  // every point than the cap holds the cap). d_vx·√gap is a lower bound of the distance from any location
  // in g to any stored point. Computed by load (three separable passes, O(voxels · cap)). Outside the grid: 0.
  [[nodiscard]] std::uint32_t gap_sq(const std::array<std::int64_t, 3>& g) const;
  [[nodiscard]] std::uint32_t gap_cap_sq() const { return gap_cap_ * gap_cap_; }
  // True when the gap field proves that no stored point lies within `radius` of segment [a, b]: samples
  // every ≤ d_vx along the segment, each at most half a spacing σ from any point of it, and every sample's
  // voxel is farther than radius + σ/2 from every occupied voxel. `nearest` answers such a query without
  // traversing; false means "not proven" (also for segments leaving the grid or longer than 64 voxels).
  [[nodiscard]] bool nothing_within(const Vec3& a, const Vec3& b, double radius) const;
  // Voxel index g of (4.38)/(4.39) for a point (floor((p − bounds_min)/d_vx)); false outside the grid.
  [[nodiscard]] bool voxel_of(const Vec3& p, std::array<std::int64_t, 3>& g) const;
  [[nodiscard]] std::span<const MapPoint> voxel_points(const std::array<std::int64_t, 3>& g) const;
  // Bytes of storage reserved at construction.
  [[nodiscard]] std::size_t reserved_bytes() const;

  struct Node {
    float lo[3];
    float hi[3];
    std::uint32_t first_or_right;  // leaf: first point; inner: index of the right child (left = this + 1)
    std::uint32_t count;           // leaf: number of points (> 0); inner: 0
  };
  static constexpr int kMaxDepth = 96;  // traversal stack capacity; load refuses deeper hierarchies

 private:
  // No stored point in the voxels meeting the box [lo, hi] (from the prefix sums; conservative: a
  // voxel more on every side).
  [[nodiscard]] bool box_is_empty(const Vec3& lo, const Vec3& hi) const;
  std::uint32_t build_voxels(std::uint32_t first, std::uint32_t count, int depth, bool& ok);
  std::uint32_t build_points(std::uint32_t first, std::uint32_t count, int depth, bool& ok);
  std::int64_t linear(std::int64_t x, std::int64_t y, std::int64_t z) const { return x + nx_ * (y + ny_ * z); }
  // Linear voxel index of a finite point, or -1 outside the grid: voxel_of's arithmetic, without the
  // std::array round trip (load calls it twice per point).
  std::int64_t cell_of(const MapPoint& p) const;
  // Fills gap_sq_ from the voxel counts (load).
  void build_gap_field();

  MapConfig config_;
  std::int64_t nx_ = 0, ny_ = 0, nz_ = 0;
  std::size_t cells_ = 0;
  std::size_t node_capacity_ = 0;
  std::unique_ptr<MapPoint[]> points_;
  std::unique_ptr<std::uint32_t[]> voxel_begin_;     // cells_ + 1 (CSR)
  std::unique_ptr<std::uint32_t[]> occupied_list_;   // occupied voxel ids (≤ cells_)
  std::unique_ptr<std::uint32_t[]> scratch_;         // cursors during load, then the window prefix sums
  std::unique_ptr<Node[]> nodes_;
  std::unique_ptr<std::uint16_t[]> gap_sq_;         // cells_: the voxel gap field (gap_sq above)
  std::unique_ptr<std::uint16_t[]> gap_line_;       // max(nx, ny, nz): one grid line, for the gap passes
  std::uint32_t gap_cap_ = 0;                       // voxels; the field is exact below gap_cap_²
  std::size_t size_ = 0;
  std::uint64_t generation_ = 0;
  std::size_t occupied_ = 0;
  std::size_t node_count_ = 0;
  std::size_t max_points_per_query_ = 0;
  std::size_t max_points_per_voxel_ = 0;
  bool prefix_valid_ = false;  // scratch_ holds the voxel-count prefix sums of the current content
};

}  // namespace vf2::field
