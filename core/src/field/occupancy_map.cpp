// Occupancy voxel grid and nearest-point queries. Construction allocates; load and the queries do not.
#include "vf2/core/field/occupancy_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "vf2/core/field/geometry.hpp"

namespace vf2::field {
namespace {

Vec3 to_vec(const MapPoint& p) { return p.cast<double>(); }
// float → double is exact; spelled out for clang's -Wdouble-promotion.
Vec3 node_lo(const OccupancyMap::Node& n) {
  return Vec3(static_cast<double>(n.lo[0]), static_cast<double>(n.lo[1]), static_cast<double>(n.lo[2]));
}
Vec3 node_hi(const OccupancyMap::Node& n) {
  return Vec3(static_cast<double>(n.hi[0]), static_cast<double>(n.hi[1]), static_cast<double>(n.hi[2]));
}

// Rounding in the bound computations is far below this; subtracting it keeps every bound conservative.
constexpr double kBoundMargin = 1e-9;

double point_aabb_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = (lo - p).cwiseMax(p - hi).cwiseMax(Vec3::Zero());
  return d.norm();
}

// Squared distance to the segment; the value the search minimises for SSB links.
struct SegmentMetric {
  Vec3 a, b, ab;
  double len_sq;
  Vec3 inv_ab;  // 1/ab[k] per axis, computed once per query (the slab test used to divide per node)
  Vec3 smin, smax;      // the segment's bounding box, for the gap part of the lower bound
  double inv_len_sq;    // 1/‖ab‖² (0 for a point), for the sphere part
  SegmentMetric(const Vec3& a_, const Vec3& b_)
      : a(a_), b(b_), ab(b_ - a_), len_sq(ab.squaredNorm()), smin(a_.cwiseMin(b_)), smax(a_.cwiseMax(b_)),
        inv_len_sq(len_sq > 0.0 ? 1.0 / len_sq : 0.0) {
    for (int k = 0; k < 3; ++k) inv_ab[k] = ab[k] != 0.0 ? 1.0 / ab[k] : 0.0;
  }
  // segment_aabb_lower_bound (geometry.hpp) inline, with the per-query parts computed once: the larger of
  // the gap between the node box and the segment's box, and the distance from the box centre to the
  // segment minus the half diagonal, each ≤ the true distance. Multiplying by 1/‖ab‖² instead of dividing
  // moves the projection by rounding only (~1e-16 m at these sizes), far below the 1e-9 m margin the
  // caller subtracts; the bound only prunes and orders, the answer is still brute force's.
  [[nodiscard]] double lower_bound(const OccupancyMap::Node& n) const {
    double gap_sq = 0.0, diag_sq = 0.0, dist_sq = 0.0;
    Vec3 ap;
    for (int k = 0; k < 3; ++k) {
      const double lo = static_cast<double>(n.lo[k]), hi = static_cast<double>(n.hi[k]);
      const double g = std::max(std::max(lo - smax[k], smin[k] - hi), 0.0);
      gap_sq += g * g;
      diag_sq += (hi - lo) * (hi - lo);
      ap[k] = 0.5 * (lo + hi) - a[k];
    }
    double u = ap.dot(ab) * inv_len_sq;
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    for (int k = 0; k < 3; ++k) {
      const double d = ap[k] - u * ab[k];
      dist_sq += d * d;
    }
    return std::max(std::sqrt(gap_sq), std::sqrt(dist_sq) - 0.5 * std::sqrt(diag_sq));
  }
  [[nodiscard]] double value(const Vec3& p) const { return point_segment_distance_sq(p, a, ab, len_sq); }
  [[nodiscard]] double distance(double v) const { return std::sqrt(v); }
  // Can the node hold a point with value ≤ best? The segment must meet the box grown by √best on every
  // side (a superset of box ⊕ ball(√best)): a slab test, cheap and much tighter than the Euclidean bound
  // for segments running diagonally past large flat boxes; then the Euclidean bound below.
  mutable double cached_best = -1.0;  // √best is needed per node; recomputed only when best changes
  mutable double cached_grow = 0.0;
  mutable double cached_root = 0.0;   // √best, without the margin
  [[nodiscard]] bool may_contain(const OccupancyMap::Node& n, double best, double& key) const {
    if (best != cached_best) {
      cached_best = best;
      cached_root = std::sqrt(best);
      cached_grow = cached_root + kBoundMargin;
    }
    const double grow = cached_grow;
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 3; ++k) {
      const double lo = static_cast<double>(n.lo[k]) - grow;
      const double hi = static_cast<double>(n.hi[k]) + grow;
      if (ab[k] == 0.0) {
        if (a[k] < lo || a[k] > hi) return false;
        continue;
      }
      double ta = (lo - a[k]) * inv_ab[k], tb = (hi - a[k]) * inv_ab[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    // Euclidean lower bound (segment_aabb_lower_bound: the larger of the gap to the segment's bounding
    // box and the sphere around the node box), lowered by the margin: tighter than the slab test for
    // segments passing a box corner. It also orders the children (nearer first).
    key = lower_bound(n) - kBoundMargin;
    return key <= cached_root;
  }
  [[nodiscard]] bool leaf_may_contain(const OccupancyMap::Node&, double) const { return true; }
};

// ‖p − a‖ + ‖p − b‖, the numerator of Cx (3.41), for EB links.
struct EllipsoidMetric {
  Vec3 a, b;
  [[nodiscard]] double value(const Vec3& p) const { return (p - a).norm() + (p - b).norm(); }
  [[nodiscard]] double bound(const OccupancyMap::Node& n) const {
    const Vec3 lo = node_lo(n);
    const Vec3 hi = node_hi(n);
    return point_aabb_distance(a, lo, hi) + point_aabb_distance(b, lo, hi) - kBoundMargin;
  }
  [[nodiscard]] double distance(double v) const { return v; }
  // The lower bound both prunes and orders.
  [[nodiscard]] bool may_contain(const OccupancyMap::Node& n, double best, double& key) const {
    key = bound(n);
    return key <= best;
  }
  [[nodiscard]] bool leaf_may_contain(const OccupancyMap::Node&, double) const { return true; }
};

// Brute force with the same value function and the same tie rule (smaller value, then smaller index).
template <typename Metric>
NearestResult brute(std::span<const MapPoint> pts, const Metric& m, double limit) {
  NearestResult r;
  double best = limit;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double v = m.value(to_vec(pts[i]));
    if (v < best || (v == best && !r.found)) {
      best = v;
      r.found = true;
      r.index = static_cast<std::uint32_t>(i);
    }
  }
  r.visited = static_cast<std::uint32_t>(pts.size());
  if (r.found) {
    r.point = to_vec(pts[r.index]);
    r.distance = m.distance(best);
  }
  return r;
}

}  // namespace

OccupancyMap::OccupancyMap(const MapConfig& config) : config_(config) {
  if (!(config.voxel_size > 0.0) || !std::isfinite(config.voxel_size))
    throw std::invalid_argument("map: voxel_size must be > 0, got " + std::to_string(config.voxel_size));
  if (!config.bounds_min.allFinite() || !config.bounds_max.allFinite() ||
      (config.bounds_max - config.bounds_min).minCoeff() <= 0.0)
    throw std::invalid_argument("map: bounds_max must exceed bounds_min on every axis");
  if (config.leaf_size < 1 || config.leaf_size > 256)
    throw std::invalid_argument("map: leaf_size must be in [1, 256], got " + std::to_string(config.leaf_size));
  if (config.max_points < 1 || config.max_points >= std::numeric_limits<std::uint32_t>::max() / 2)
    throw std::invalid_argument("map: max_points must be in [1, 2^31), got " + std::to_string(config.max_points));
  const Vec3 extent = (config.bounds_max - config.bounds_min) / config.voxel_size;
  const double cells_d = std::ceil(extent.x()) * std::ceil(extent.y()) * std::ceil(extent.z());
  if (cells_d > static_cast<double>(config.max_voxels))
    throw std::invalid_argument("map: the bounds need " + std::to_string(static_cast<long long>(cells_d)) +
                                " voxels of " + std::to_string(config.voxel_size) + " m, more than max_voxels = " +
                                std::to_string(config.max_voxels));
  nx_ = static_cast<std::int64_t>(std::ceil(extent.x()));
  ny_ = static_cast<std::int64_t>(std::ceil(extent.y()));
  nz_ = static_cast<std::int64_t>(std::ceil(extent.z()));
  cells_ = static_cast<std::size_t>(nx_ * ny_ * nz_);
  const std::size_t prefix_cells = static_cast<std::size_t>((nx_ + 1) * (ny_ + 1) * (nz_ + 1));
  // Leaves: at most one per occupied voxel with ≤ leaf_size points, plus, for bigger voxels, median
  // splits leave ≥ leaf_size/2 points per leaf. Nodes of a binary tree: < 2 × leaves.
  const std::size_t half_leaf = std::max<std::size_t>(1, config.leaf_size / 2);
  const std::size_t leaves = std::min(config.max_points, cells_) + config.max_points / half_leaf + 1;
  node_capacity_ = 2 * leaves;
  // "for_overwrite": no zero-fill. Every element is written by `load` before it is read (points below
  // size_, nodes below node_count_, the occupied list below occupied_, the scratch is cleared per use), so
  // zeroing here only cost time and faulted in pages that a load may never touch (≈ 0.5 s and ~50 MiB of
  // unused node capacity at 10 M points). voxel_begin_ is read by queries on an empty map: it is cleared.
  points_ = std::make_unique_for_overwrite<MapPoint[]>(config.max_points);
  voxel_begin_ = std::make_unique_for_overwrite<std::uint32_t[]>(cells_ + 1);
  occupied_list_ = std::make_unique_for_overwrite<std::uint32_t[]>(std::min(cells_, config.max_points));
  scratch_ = std::make_unique_for_overwrite<std::uint32_t[]>(std::max(cells_ + 1, prefix_cells));
  nodes_ = std::make_unique_for_overwrite<Node[]>(node_capacity_);
  std::fill_n(voxel_begin_.get(), cells_ + 1, 0u);
  // The gap field needs to reach the largest influence radius (≤ E/2, E = L + 2R) plus the sampling's
  // half spacing (≤ d_vx/2): ⌈E/(2 d_vx)⌉ + 2 voxels. Capped at 16 so that load stays O(voxels × 99);
  // beyond the cap the field says only "at least the cap", which is still a true lower bound.
  const double reach = std::ceil(0.5 * config.max_query_extent / config.voxel_size) + 2.0;
  gap_cap_ = static_cast<std::uint32_t>(std::clamp(std::isfinite(reach) ? reach : 16.0, 1.0, 16.0));
  gap_sq_ = std::make_unique_for_overwrite<std::uint16_t[]>(cells_);
  gap_line_ = std::make_unique_for_overwrite<std::uint16_t[]>(static_cast<std::size_t>(std::max({nx_, ny_, nz_})));
}

OccupancyMap::~OccupancyMap() = default;

std::size_t OccupancyMap::reserved_bytes() const {
  const std::size_t prefix_cells = static_cast<std::size_t>((nx_ + 1) * (ny_ + 1) * (nz_ + 1));
  return config_.max_points * sizeof(MapPoint) + (cells_ + 1) * 4 + std::min(cells_, config_.max_points) * 4 +
         std::max(cells_ + 1, prefix_cells) * 4 + node_capacity_ * sizeof(Node) + cells_ * sizeof(std::uint16_t) +
         static_cast<std::size_t>(std::max({nx_, ny_, nz_})) * sizeof(std::uint16_t);
}

void OccupancyMap::build_gap_field() {
  // gap²(v) = min over occupied u of Σ_k f(|v_k − u_k|), f(d) = max(d − 1, 0)² (the squared distance
  // between the two voxel boxes, in voxels). The sum is separable: a min-plus pass of f along x over the
  // occupancy (0 where occupied, the cap elsewhere), then along y, then along z. An occupied u with
  // some |Δ_k| > K has gap² ≥ K², so windows of |d| ≤ K and values capped at K² give min(gap², K²)
  // exactly (capping a partial sum at K² cannot lower a result below K²).
  const std::uint32_t K = gap_cap_, cap = K * K;
  std::array<std::uint32_t, 17> f{};
  for (std::uint32_t d = 0; d <= K; ++d) f[d] = d == 0 ? 0 : (d - 1) * (d - 1);
  std::uint16_t* g = gap_sq_.get();
  std::uint16_t* line = gap_line_.get();
  const auto cap16 = static_cast<std::uint16_t>(cap);
  for (std::size_t c = 0; c < cells_; ++c) g[c] = voxel_begin_[c + 1] > voxel_begin_[c] ? 0 : cap16;
  auto pass = [&](std::int64_t n, std::int64_t stride, std::int64_t lines_a, std::int64_t step_a,
                  std::int64_t lines_b, std::int64_t step_b) {
    const auto k = static_cast<std::int64_t>(K);
    for (std::int64_t j = 0; j < lines_b; ++j)
      for (std::int64_t i = 0; i < lines_a; ++i) {
        const std::int64_t base = i * step_a + j * step_b;
        for (std::int64_t t = 0; t < n; ++t) line[t] = g[static_cast<std::size_t>(base + t * stride)];
        for (std::int64_t t = 0; t < n; ++t) {
          std::uint32_t best = cap;
          const std::int64_t d0 = std::max(-k, -t), d1 = std::min(k, n - 1 - t);
          for (std::int64_t d = d0; d <= d1; ++d)
            best = std::min(best, line[t + d] + f[static_cast<std::size_t>(d < 0 ? -d : d)]);
          g[static_cast<std::size_t>(base + t * stride)] = static_cast<std::uint16_t>(best);
        }
      }
  };
  pass(nx_, 1, ny_, nx_, nz_, nx_ * ny_);         // along x: lines over (y, z)
  pass(ny_, nx_, nx_, 1, nz_, nx_ * ny_);         // along y: lines over (x, z)
  pass(nz_, nx_ * ny_, nx_, 1, ny_, nx_);         // along z: lines over (x, y)
}

std::uint32_t OccupancyMap::gap_sq(const std::array<std::int64_t, 3>& g) const {
  if (!prefix_valid_ || g[0] < 0 || g[1] < 0 || g[2] < 0 || g[0] >= nx_ || g[1] >= ny_ || g[2] >= nz_) return 0;
  return gap_sq_[static_cast<std::size_t>(linear(g[0], g[1], g[2]))];
}

bool OccupancyMap::nothing_within(const Vec3& a, const Vec3& b, double radius) const {
  if (size_ == 0) return true;
  if (!prefix_valid_) return false;
  const double h = config_.voxel_size;
  const Vec3 ab = b - a;
  const double len = ab.norm();
  const double pieces = std::ceil(len / h);
  if (!(pieces <= 64.0) || !a.allFinite() || !std::isfinite(radius)) return false;  // also NaN
  const int n = std::max(1, static_cast<int>(pieces));
  // Samples a + ab·j/n, j = 0..n: every point of the segment is within σ/2 = len/(2n) ≤ d_vx/2 of one.
  // A sample in voxel v is ≥ d_vx·√gap²(v) from every stored point, so the segment is > radius from all
  // of them when every sample has d_vx·√gap² > radius + σ/2 (+ the margin, for rounding).
  const double thr = (radius + 0.5 * len / n + kBoundMargin) / h;
  const double thr_sq = thr * thr;
  if (!(thr_sq < static_cast<double>(gap_cap_ * gap_cap_))) return false;  // beyond what the field proves
  const Vec3 ra = (a - config_.bounds_min) / h;
  const Vec3 rd = ab / h;
  for (int j = 0; j <= n; ++j) {
    const Vec3 r = ra + rd * (static_cast<double>(j) / n);
    if (!(r.x() >= 0.0 && r.y() >= 0.0 && r.z() >= 0.0 && r.x() < static_cast<double>(nx_) &&
          r.y() < static_cast<double>(ny_) && r.z() < static_cast<double>(nz_)))
      return false;  // a sample outside the grid: not proven (points outside the bounds are not stored,
                     // but the segment may come back in)
    const std::int64_t vx = static_cast<std::int64_t>(r.x()), vy = static_cast<std::int64_t>(r.y()),
                       vz = static_cast<std::int64_t>(r.z());
    if (static_cast<double>(gap_sq_[static_cast<std::size_t>(linear(vx, vy, vz))]) > thr_sq) continue;
    // Not proven from the sample's own voxel v. A neighbour w proves it too: for any occupied u,
    // |x − p| ≥ dist(y, box u) − |x − y| with y the point of box w nearest to x, so every stored point is
    // ≥ d_vx·(√gap²(w) − δ_w) from x, δ_w = the distance from x to box w in voxels (a sample near the
    // far side of its voxel gains up to a voxel this way).
    const double fx = r.x() - static_cast<double>(vx), fy = r.y() - static_cast<double>(vy),
                 fz = r.z() - static_cast<double>(vz);  // the sample's place inside v, in [0, 1)
    const double need = thr - kBoundMargin / h;          // in voxels, still with the margin inside thr
    bool proven = false;
    for (int dz = -1; dz <= 1 && !proven; ++dz)
      for (int dy = -1; dy <= 1 && !proven; ++dy)
        for (int dx = -1; dx <= 1 && !proven; ++dx) {
          const std::int64_t wx = vx + dx, wy = vy + dy, wz = vz + dz;
          if ((dx | dy | dz) == 0 || wx < 0 || wy < 0 || wz < 0 || wx >= nx_ || wy >= ny_ || wz >= nz_) continue;
          const double ex = dx < 0 ? fx : (dx > 0 ? 1.0 - fx : 0.0);
          const double ey = dy < 0 ? fy : (dy > 0 ? 1.0 - fy : 0.0);
          const double ez = dz < 0 ? fz : (dz > 0 ? 1.0 - fz : 0.0);
          const double delta = std::sqrt(ex * ex + ey * ey + ez * ez);
          const double g = static_cast<double>(gap_sq_[static_cast<std::size_t>(linear(wx, wy, wz))]);
          proven = std::sqrt(g) - delta > need + kBoundMargin / h;
        }
    if (!proven) return false;
  }
  return true;
}

bool OccupancyMap::voxel_of(const Vec3& p, std::array<std::int64_t, 3>& g) const {
  const Vec3 r = (p - config_.bounds_min) / config_.voxel_size;  // (4.39): floor(p / d_vx), offset by the bounds
  if (!r.allFinite()) return false;
  for (int k = 0; k < 3; ++k) g[static_cast<std::size_t>(k)] = static_cast<std::int64_t>(std::floor(r[k]));
  return g[0] >= 0 && g[1] >= 0 && g[2] >= 0 && g[0] < nx_ && g[1] < ny_ && g[2] < nz_;
}

std::int64_t OccupancyMap::cell_of(const MapPoint& p) const {
  // The same double arithmetic as voxel_of ((4.39): floor((p − bounds_min)/d_vx), a true division), so
  // both always agree. The range test is made on r before the integer conversion: floor(r) ≥ 0 ⟺ r ≥ 0
  // and floor(r) < n ⟺ r < n for an integer n, and a huge r is then never converted.
  const double h = config_.voxel_size;
  const double rx = (static_cast<double>(p.x()) - config_.bounds_min.x()) / h;
  const double ry = (static_cast<double>(p.y()) - config_.bounds_min.y()) / h;
  const double rz = (static_cast<double>(p.z()) - config_.bounds_min.z()) / h;
  if (!(rx >= 0.0 && ry >= 0.0 && rz >= 0.0 && rx < static_cast<double>(nx_) && ry < static_cast<double>(ny_) &&
        rz < static_cast<double>(nz_)))
    return -1;  // also every NaN (comparisons with NaN are false); an infinite r fails r < n
  return linear(static_cast<std::int64_t>(rx), static_cast<std::int64_t>(ry), static_cast<std::int64_t>(rz));
}

std::span<const MapPoint> OccupancyMap::voxel_points(const std::array<std::int64_t, 3>& g) const {
  if (g[0] < 0 || g[1] < 0 || g[2] < 0 || g[0] >= nx_ || g[1] >= ny_ || g[2] >= nz_) return {};
  const auto c = static_cast<std::size_t>(linear(g[0], g[1], g[2]));
  return {points_.get() + voxel_begin_[c], voxel_begin_[c + 1] - voxel_begin_[c]};
}

LoadReport OccupancyMap::load(std::span<const MapPoint> cloud) {
  LoadReport rep;
  rep.requested = cloud.size();
  rep.capacity = config_.max_points;
  size_ = 0;
  occupied_ = 0;
  node_count_ = 0;
  max_points_per_query_ = 0;
  max_points_per_voxel_ = 0;
  prefix_valid_ = false;  // scratch_ is about to hold the counting sort's cursors
  std::fill_n(voxel_begin_.get(), cells_ + 1, 0u);
  if (cloud.size() > config_.max_points) {
    rep.status = Status::CapacityExceeded;
    rep.message = "map: cloud of " + std::to_string(cloud.size()) + " points exceeds the capacity of " +
                  std::to_string(config_.max_points) + " points ([map] max_points); refused, map left empty";
    return rep;
  }
  // Counting sort by voxel: count, prefix, scatter (stable: a voxel's points keep the cloud's order,
  // which the median splits below start from). The voxel is computed twice (count, scatter) rather than
  // stored: storing it would cost 4 B per point of capacity, recomputing it is a few flops.
  std::uint32_t* count = scratch_.get();
  std::fill_n(count, cells_ + 1, 0u);
  for (const MapPoint& p : cloud) {
    if (!p.allFinite()) {
      ++rep.non_finite;
      continue;
    }
    const std::int64_t c = cell_of(p);
    if (c < 0) {
      ++rep.outside;
      continue;
    }
    ++count[c];
  }
  std::uint32_t running = 0;
  for (std::size_t c = 0; c < cells_; ++c) {
    voxel_begin_[c] = running;
    running += count[c];
    if (count[c] > 0) {
      occupied_list_[occupied_++] = static_cast<std::uint32_t>(c);
      max_points_per_voxel_ = std::max<std::size_t>(max_points_per_voxel_, count[c]);
    }
    count[c] = voxel_begin_[c];  // becomes the scatter cursor
  }
  voxel_begin_[cells_] = running;
  MapPoint* const out = points_.get();
  for (const MapPoint& p : cloud) {
    if (!p.allFinite()) continue;
    const std::int64_t c = cell_of(p);
    if (c >= 0) out[count[c]++] = p;
  }
  size_ = running;
  rep.accepted = size_;
  ++generation_;

  if (occupied_ > 0) {
    bool ok = true;
    build_voxels(0, static_cast<std::uint32_t>(occupied_), 0, ok);
    if (!ok) {
      const std::size_t occupied = occupied_, points = size_;
      size_ = 0;
      occupied_ = 0;
      node_count_ = 0;
      std::fill_n(voxel_begin_.get(), cells_ + 1, 0u);
      rep.status = Status::CapacityExceeded;
      rep.accepted = 0;
      rep.message = "map: the hierarchy over " + std::to_string(points) + " points in " +
                    std::to_string(occupied) + " occupied voxels exceeds its node capacity of " +
                    std::to_string(node_capacity_) + " nodes or the traversal depth of " + std::to_string(kMaxDepth - 2) +
                    "; refused, map left empty";
      return rep;
    }
  }

  // Visit bound: the largest number of points in any w×w×w window of voxels, w = ⌈E/h⌉ + 1. The prefix
  // sums stay in scratch_ (nothing else uses it until the next load) for max_points_in_window.
  const std::int64_t px = nx_ + 1, py = ny_ + 1;
  std::uint32_t* prefix = scratch_.get();  // S[x][y][z] = points in voxels [0,x)×[0,y)×[0,z)
  auto S = [&](std::int64_t x, std::int64_t y, std::int64_t z) -> std::uint32_t& {
    return prefix[static_cast<std::size_t>(x + px * (y + py * z))];
  };
  for (std::int64_t z = 0; z <= nz_; ++z)
    for (std::int64_t y = 0; y <= ny_; ++y)
      for (std::int64_t x = 0; x <= nx_; ++x) {
        if (x == 0 || y == 0 || z == 0) {
          S(x, y, z) = 0;
          continue;
        }
        const auto c = static_cast<std::size_t>(linear(x - 1, y - 1, z - 1));
        const std::uint32_t here = voxel_begin_[c + 1] - voxel_begin_[c];
        S(x, y, z) = here + S(x - 1, y, z) + S(x, y - 1, z) + S(x, y, z - 1) - S(x - 1, y - 1, z) -
                     S(x - 1, y, z - 1) - S(x, y - 1, z - 1) + S(x - 1, y - 1, z - 1);
      }
  prefix_valid_ = true;
  build_gap_field();
  max_points_per_query_ = max_points_in_window(config_.max_query_extent);

  rep.message = "map: " + std::to_string(size_) + " of " + std::to_string(cloud.size()) + " points loaded (" +
                std::to_string(rep.outside) + " outside the bounds, " + std::to_string(rep.non_finite) +
                " non-finite), " + std::to_string(occupied_) + " occupied voxels, " + std::to_string(node_count_) +
                " nodes; at most " + std::to_string(max_points_per_query_) + " points per query";
  return rep;
}

std::size_t OccupancyMap::max_points_in_window(double extent) const {
  return max_points_in_window(extent, config_.bounds_min, config_.bounds_max);
}

std::size_t OccupancyMap::max_points_in_window(double extent, const Vec3& lo, const Vec3& hi) const {
  if (!prefix_valid_ || size_ == 0) return 0;
  if (!(extent <= config_.max_query_extent)) return size_;  // beyond the configured extent (or NaN)
  if (!lo.allFinite() || !hi.allFinite()) return size_;
  const auto w = static_cast<std::int64_t>(std::ceil(std::max(extent, 0.0) / config_.voxel_size)) + 1;
  const std::int64_t px = nx_ + 1, py = ny_ + 1;
  const std::uint32_t* prefix = scratch_.get();
  auto S = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return prefix[static_cast<std::size_t>(x + px * (y + py * z))];
  };
  const std::int64_t wx = std::min(w, nx_), wy = std::min(w, ny_), wz = std::min(w, nz_);
  // A query inside [lo, hi] touches only voxels of the index range [r0, r1] of that box (one voxel wider
  // on each side: rounding in the division never leaves one out). The windows below are named by their
  // upper corner e (exclusive voxel index, window = [e − w, e)); one of them holds the query's voxels: the
  // one starting at the query's lowest voxel b0 ∈ [r0, r1], moved down to fit in the grid. Its e lies in
  // [r0 + 1, r1 + w], clamped to [w, n] — only those are counted, and of each only its voxels in [r0, r1].
  std::int64_t e0[3], e1[3], c0[3], c1[3];  // window upper corners; the region's voxel range [c0, c1)
  const std::int64_t n[3] = {nx_, ny_, nz_};
  const std::int64_t wk[3] = {wx, wy, wz};
  for (int k = 0; k < 3; ++k) {
    const double h = config_.voxel_size;
    const double r0 = std::floor((lo[k] - config_.bounds_min[k]) / h) - 1.0;
    const double r1 = std::floor((hi[k] - config_.bounds_min[k]) / h) + 1.0;
    const auto nk = static_cast<double>(n[k]);
    if (!(r0 <= nk - 1.0) || !(r1 >= 0.0) || !(r0 <= r1)) return 0;  // no stored point can be there
    const auto i0 = static_cast<std::int64_t>(std::max(r0, 0.0));
    const auto i1 = static_cast<std::int64_t>(std::min(r1, nk - 1.0));
    c0[k] = i0;
    c1[k] = i1 + 1;
    e0[k] = std::clamp<std::int64_t>(i0 + 1, wk[k], n[k]);
    e1[k] = std::clamp<std::int64_t>(i1 + wk[k], wk[k], n[k]);
  }
  // Only the window's voxels inside the region's range count: the query's voxels are all there.
  std::uint32_t best = 0;
  for (std::int64_t z = e0[2]; z <= e1[2]; ++z)
    for (std::int64_t y = e0[1]; y <= e1[1]; ++y)
      for (std::int64_t x = e0[0]; x <= e1[0]; ++x) {
        const std::int64_t x0 = std::max(x - wx, c0[0]), y0 = std::max(y - wy, c0[1]), z0 = std::max(z - wz, c0[2]);
        const std::int64_t x1 = std::min(x, c1[0]), y1 = std::min(y, c1[1]), z1 = std::min(z, c1[2]);
        if (x0 >= x1 || y0 >= y1 || z0 >= z1) continue;
        const std::uint32_t s = S(x1, y1, z1) - S(x0, y1, z1) - S(x1, y0, z1) - S(x1, y1, z0) + S(x0, y0, z1) +
                                S(x0, y1, z0) + S(x1, y0, z0) - S(x0, y0, z0);
        best = std::max(best, s);
      }
  return best;
}

std::uint32_t OccupancyMap::build_voxels(std::uint32_t first, std::uint32_t count, int depth, bool& ok) {
  if (!ok) return 0;
  if (count == 1) {
    const std::uint32_t c = occupied_list_[first];
    return build_points(voxel_begin_[c], voxel_begin_[c + 1] - voxel_begin_[c], depth, ok);
  }
  if (node_count_ >= node_capacity_ || depth >= kMaxDepth - 2) {
    ok = false;
    return 0;
  }
  const auto idx = static_cast<std::uint32_t>(node_count_++);
  auto coord = [this](std::uint32_t cell, int axis) -> std::int64_t {
    const std::int64_t c = cell;
    if (axis == 0) return c % nx_;
    if (axis == 1) return (c / nx_) % ny_;
    return c / (nx_ * ny_);
  };
  std::array<std::int64_t, 3> lo{std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::max(),
                                 std::numeric_limits<std::int64_t>::max()};
  std::array<std::int64_t, 3> hi{-1, -1, -1};
  for (std::uint32_t i = first; i < first + count; ++i)
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      lo[kk] = std::min(lo[kk], coord(occupied_list_[i], k));
      hi[kk] = std::max(hi[kk], coord(occupied_list_[i], k));
    }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (hi[static_cast<std::size_t>(k)] - lo[static_cast<std::size_t>(k)] >
        hi[static_cast<std::size_t>(axis)] - lo[static_cast<std::size_t>(axis)])
      axis = k;
  const std::uint32_t half = count / 2;
  std::uint32_t* base = occupied_list_.get() + first;
  std::nth_element(base, base + half, base + count, [&](std::uint32_t x, std::uint32_t y) {
    const std::int64_t cx = coord(x, axis), cy = coord(y, axis);
    return cx != cy ? cx < cy : x < y;
  });
  const std::uint32_t left = build_voxels(first, half, depth + 1, ok);
  const std::uint32_t right = build_voxels(first + half, count - half, depth + 1, ok);
  if (!ok) return 0;
  Node& n = nodes_[idx];
  for (int k = 0; k < 3; ++k) {
    n.lo[k] = std::min(nodes_[left].lo[k], nodes_[right].lo[k]);
    n.hi[k] = std::max(nodes_[left].hi[k], nodes_[right].hi[k]);
  }
  n.first_or_right = right;
  n.count = 0;
  return idx;
}

namespace {
// The median split's order: along the split axis, ties broken by x, y, z so the order is a pure function
// of the point set. One type per axis (the axis is a compile-time constant, not an index per comparison);
// the comparisons give the same answers as a single comparator with a run-time axis, so std::nth_element
// makes the same moves and the resulting order is the same.
template <int Axis>
struct SplitLess {
  bool operator()(const MapPoint& x, const MapPoint& y) const {
    if (x[Axis] != y[Axis]) return x[Axis] < y[Axis];
    if (x[0] != y[0]) return x[0] < y[0];
    if (x[1] != y[1]) return x[1] < y[1];
    return x[2] < y[2];
  }
};

// Bounding box of pts[0, count), count ≥ 1. std::min/max with the running value first, as Eigen's
// cwiseMin/cwiseMax (the same result also for ±0).
void bounding_box(const MapPoint* pts, std::uint32_t count, float lo[3], float hi[3]) {
  float lx = pts[0].x(), ly = pts[0].y(), lz = pts[0].z();
  float hx = lx, hy = ly, hz = lz;
  for (std::uint32_t i = 1; i < count; ++i) {
    const float x = pts[i].x(), y = pts[i].y(), z = pts[i].z();
    lx = std::min(lx, x);
    ly = std::min(ly, y);
    lz = std::min(lz, z);
    hx = std::max(hx, x);
    hy = std::max(hy, y);
    hz = std::max(hz, z);
  }
  lo[0] = lx;
  lo[1] = ly;
  lo[2] = lz;
  hi[0] = hx;
  hi[1] = hy;
  hi[2] = hz;
}
}  // namespace

std::uint32_t OccupancyMap::build_points(std::uint32_t first, std::uint32_t count, int depth, bool& ok) {
  if (!ok) return 0;
  if (node_count_ >= node_capacity_ || depth >= kMaxDepth - 2) {
    ok = false;
    return 0;
  }
  const auto idx = static_cast<std::uint32_t>(node_count_++);
  MapPoint* base = points_.get() + first;
  Node& n = nodes_[idx];
  bounding_box(base, count, n.lo, n.hi);
  if (count <= config_.leaf_size) {
    n.first_or_right = first;
    n.count = count;
    return idx;
  }
  // Split the longest side (the first of equal ones) at the median.
  const float ex = n.hi[0] - n.lo[0], ey = n.hi[1] - n.lo[1], ez = n.hi[2] - n.lo[2];
  int axis = 0;
  if (ey > ex) axis = 1;
  if (ez > (axis == 1 ? ey : ex)) axis = 2;
  const std::uint32_t half = count / 2;
  if (axis == 0) std::nth_element(base, base + half, base + count, SplitLess<0>{});
  else if (axis == 1) std::nth_element(base, base + half, base + count, SplitLess<1>{});
  else std::nth_element(base, base + half, base + count, SplitLess<2>{});
  build_points(first, half, depth + 1, ok);
  const std::uint32_t right = build_points(first + half, count - half, depth + 1, ok);
  if (!ok) return 0;
  n.first_or_right = right;  // the left child is idx + 1
  n.count = 0;
  return idx;
}

namespace {
template <typename Metric>
NearestResult finish(NearestResult r, const MapPoint* pts, const Metric& m, double best, std::uint32_t visited,
                     std::uint32_t nodes_visited) {
  r.visited = visited;
  r.nodes = nodes_visited;
  if (r.found) {
    r.point = to_vec(pts[r.index]);
    r.distance = m.distance(best);
  }
  return r;
}

// Branch and bound, nearer child first. A child is pushed only if it may hold a point with value ≤ best
// (ties are still explored, so the smallest index among equal values wins as in brute force); when best
// has improved since the push, the test is repeated at the pop.
template <typename Metric>
NearestResult branch_and_bound(const OccupancyMap::Node* nodes, std::size_t node_count, const MapPoint* pts,
                               std::size_t point_count, const Metric& m, double limit, std::uint32_t hint) {
  NearestResult r;
  if (node_count == 0) return r;
  struct Entry {
    std::uint32_t node;
    double best_at_push;
    double key;
  };
  std::array<Entry, OccupancyMap::kMaxDepth + 2> stack{};
  std::size_t top = 0;
  double best = limit;
  // Warm start: last tick's nearest point, if still within the limit, is an upper bound that prunes
  // from the first node on. Ties are still explored below, so the answer is the same as without it.
  if (hint < point_count) {
    const double v = m.value(to_vec(pts[hint]));
    if (v <= best) {
      best = v;
      r.found = true;
      r.index = hint;
    }
  }
  std::uint32_t visited = 0;
  std::uint32_t nodes_visited = 0;
  double key = 0.0;
  if (!m.may_contain(nodes[0], best, key)) return r.found ? finish(r, pts, m, best, 0, 0) : r;
  stack[top++] = Entry{0, best, key};
  while (top > 0) {
    Entry e = stack[--top];
    const OccupancyMap::Node& n = nodes[e.node];
    if (best != e.best_at_push && !m.may_contain(n, best, e.key)) continue;
    ++nodes_visited;
    if (n.count > 0) {
      if (!m.leaf_may_contain(n, e.key)) continue;
      for (std::uint32_t i = n.first_or_right; i < n.first_or_right + n.count; ++i) {
        const double v = m.value(to_vec(pts[i]));
        if (v < best || (v == best && (!r.found || i < r.index))) {
          best = v;
          r.found = true;
          r.index = i;
        }
      }
      visited += n.count;
      continue;
    }
    const std::uint32_t left = e.node + 1;
    const std::uint32_t right = n.first_or_right;
    double kl = 0.0, kr = 0.0;
    const bool ml = m.may_contain(nodes[left], best, kl);
    const bool mr = m.may_contain(nodes[right], best, kr);
    // Push the farther child first so the nearer one is searched first. Depth-first with two pushes per
    // level keeps the stack ≤ depth + 1 ≤ kMaxDepth entries (checked at load).
    if (ml && mr) {
      const bool left_first = kl <= kr;
      stack[top++] = left_first ? Entry{right, best, kr} : Entry{left, best, kl};
      stack[top++] = left_first ? Entry{left, best, kl} : Entry{right, best, kr};
    } else if (ml) {
      stack[top++] = Entry{left, best, kl};
    } else if (mr) {
      stack[top++] = Entry{right, best, kr};
    }
  }
  return finish(r, pts, m, best, visited, nodes_visited);
}
}  // namespace

bool OccupancyMap::box_is_empty(const Vec3& lo, const Vec3& hi) const {
  if (!prefix_valid_ || size_ == 0) return true;
  // Voxel index ranges of the box, one voxel wider on each side so that rounding in the division can
  // never leave out a voxel the box touches; clamped in double first (no out-of-range conversion).
  const double h = config_.voxel_size;
  std::int64_t i0[3], i1[3];
  const std::int64_t n[3] = {nx_, ny_, nz_};
  for (int k = 0; k < 3; ++k) {
    const double r0 = std::floor((lo[k] - config_.bounds_min[k]) / h) - 1.0;
    const double r1 = std::floor((hi[k] - config_.bounds_min[k]) / h) + 1.0;
    const auto nk = static_cast<double>(n[k]);
    if (!(r0 <= nk - 1.0) || !(r1 >= 0.0)) return true;  // entirely outside the grid (no point is stored there)
    i0[k] = static_cast<std::int64_t>(std::max(r0, 0.0));
    i1[k] = static_cast<std::int64_t>(std::min(r1, nk - 1.0)) + 1;  // exclusive
  }
  const std::int64_t px = nx_ + 1, py = ny_ + 1;
  const std::uint32_t* S = scratch_.get();
  auto at = [&](std::int64_t x, std::int64_t y, std::int64_t z) { return S[static_cast<std::size_t>(x + px * (y + py * z))]; };
  const std::uint32_t count = at(i1[0], i1[1], i1[2]) - at(i0[0], i1[1], i1[2]) - at(i1[0], i0[1], i1[2]) -
                              at(i1[0], i1[1], i0[2]) + at(i0[0], i0[1], i1[2]) + at(i0[0], i1[1], i0[2]) +
                              at(i1[0], i0[1], i0[2]) - at(i0[0], i0[1], i0[2]);
  return count == 0;
}

NearestResult OccupancyMap::nearest(const Vec3& a, const Vec3& b, double radius, std::uint32_t hint) const {
  // Every point within `radius` of the segment lies in its bounding box grown by `radius`: when the voxels
  // of that box hold no point (eight prefix-sum reads), there is nothing to find and nothing to traverse.
  if (box_is_empty(a.cwiseMin(b).array() - radius, a.cwiseMax(b).array() + radius)) return NearestResult{};
  // Then the gap field (issue #21): a few voxel reads along the segment prove that nothing is within the
  // radius for most of the queries whose box meets a surface (they used to descend the hierarchy to
  // learn that). Both tests are conservative: they return early only when brute force finds nothing.
  if (nothing_within(a, b, radius)) return NearestResult{};
  const SegmentMetric m(a, b);
  return branch_and_bound(nodes_.get(), size_ > 0 ? node_count_ : 0, points_.get(), size_, m, radius * radius, hint);
}

NearestResult OccupancyMap::nearest_ellipsoid(const Vec3& a, const Vec3& b, double max_sum, std::uint32_t hint) const {
  const EllipsoidMetric m{a, b};
  return branch_and_bound(nodes_.get(), size_ > 0 ? node_count_ : 0, points_.get(), size_, m, max_sum, hint);
}

NearestResult OccupancyMap::nearest_brute_force(const Vec3& a, const Vec3& b, double radius) const {
  const SegmentMetric m(a, b);
  return brute(points(), m, radius * radius);
}

NearestResult OccupancyMap::nearest_ellipsoid_brute_force(const Vec3& a, const Vec3& b, double max_sum) const {
  return brute(points(), EllipsoidMetric{a, b}, max_sum);
}

NearestResult OccupancyMap::nearest_thesis(const Vec3& a, const Vec3& b, double radius) const {
  // g1: voxels crossed by the centre line (3-D DDA), then g2: their 26 neighbours (§4.4.3).
  constexpr std::size_t kMaxLine = 160;
  constexpr std::size_t kMaxCells = kMaxLine * 27;
  std::array<std::int64_t, kMaxCells> cells{};
  std::size_t n_cells = 0;
  const double h = config_.voxel_size;
  const Vec3 ra = (a - config_.bounds_min) / h;
  const Vec3 rb = (b - config_.bounds_min) / h;
  std::array<std::int64_t, 3> g{static_cast<std::int64_t>(std::floor(ra.x())),
                                static_cast<std::int64_t>(std::floor(ra.y())),
                                static_cast<std::int64_t>(std::floor(ra.z()))};
  const std::array<std::int64_t, 3> g_end{static_cast<std::int64_t>(std::floor(rb.x())),
                                          static_cast<std::int64_t>(std::floor(rb.y())),
                                          static_cast<std::int64_t>(std::floor(rb.z()))};
  const Vec3 d = rb - ra;
  std::array<std::int64_t, 3> step{};
  Vec3 t_max, t_delta;
  for (int k = 0; k < 3; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (d[k] > 0.0) {
      step[kk] = 1;
      t_max[k] = (static_cast<double>(g[kk]) + 1.0 - ra[k]) / d[k];
      t_delta[k] = 1.0 / d[k];
    } else if (d[k] < 0.0) {
      step[kk] = -1;
      t_max[k] = (ra[k] - static_cast<double>(g[kk])) / -d[k];
      t_delta[k] = -1.0 / d[k];
    } else {
      step[kk] = 0;
      t_max[k] = std::numeric_limits<double>::infinity();
      t_delta[k] = std::numeric_limits<double>::infinity();
    }
  }
  std::array<std::array<std::int64_t, 3>, kMaxLine> line{};
  std::size_t n_line = 0;
  for (std::size_t it = 0; it < kMaxLine; ++it) {
    line[n_line++] = g;
    if (g == g_end) break;
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    if (t_max[axis] > 1.0) break;
    g[static_cast<std::size_t>(axis)] += step[static_cast<std::size_t>(axis)];
    t_max[axis] += t_delta[axis];
  }
  for (std::size_t i = 0; i < n_line; ++i)
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t x = line[i][0] + dx, y = line[i][1] + dy, z = line[i][2] + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) continue;
          if (n_cells < kMaxCells) cells[n_cells++] = linear(x, y, z);
        }
  std::sort(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(n_cells));
  const SegmentMetric m(a, b);
  NearestResult r;
  double best = radius * radius;
  std::uint32_t visited = 0;
  for (std::size_t i = 0; i < n_cells; ++i) {
    if (i > 0 && cells[i] == cells[i - 1]) continue;
    const auto c = static_cast<std::size_t>(cells[i]);
    for (std::uint32_t p = voxel_begin_[c]; p < voxel_begin_[c + 1]; ++p) {
      const double v = m.value(to_vec(points_[p]));
      ++visited;
      if (v < best || (v == best && (!r.found || p < r.index))) {
        best = v;
        r.found = true;
        r.index = p;
      }
    }
  }
  r.visited = visited;
  if (r.found) {
    r.point = to_vec(points_[r.index]);
    r.distance = std::sqrt(best);
  }
  return r;
}

}  // namespace vf2::field
