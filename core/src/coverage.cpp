#include "vf2/core/coverage.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace vf2 {

namespace {
constexpr std::int64_t kKeyBits = 21;  // per axis: 2M voxels along one axis is far beyond any bridge
constexpr std::int64_t kKeyMax = (std::int64_t{1} << kKeyBits) - 1;
std::uint64_t pack(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (static_cast<std::uint64_t>(i) << (2 * kKeyBits)) | (static_cast<std::uint64_t>(j) << kKeyBits) |
         static_cast<std::uint64_t>(k);
}
}  // namespace

std::string check_coverage_config(const CoverageConfig& c) {
  auto num = [](double v) {
    char b[32];
    const auto res = std::to_chars(b, b + sizeof b, v, std::chars_format::general, 6);
    return std::string(b, res.ptr);
  };
  if (!(c.spread > 0.0 && c.spread < 170.0 * kDegToRad))
    return "spread " + num(c.spread / kDegToRad) + "° must lie in (0°, 170°): the jet is a cone";
  if (!(c.target_dwell > 0.0 && std::isfinite(c.target_dwell)))
    return "target dwell " + num(c.target_dwell) + " s/m² must be > 0";
  if (!(c.voxel >= 0.002 && c.voxel <= 0.5)) return "voxel " + num(c.voxel * 1e3) + " mm must lie in [2, 500] mm";
  if (!(c.depth > 0.0 && c.depth <= 0.5)) return "depth " + num(c.depth * 1e3) + " mm must lie in (0, 500] mm";
  if (!(c.over_blast_factor > 1.0 && std::isfinite(c.over_blast_factor)))
    return "over-blast factor " + num(c.over_blast_factor) + " must be > 1 (a multiple of the target dwell)";
  if (!(c.max_stream_length > 0.0 && c.max_stream_length <= 5.0))
    return "max stream length " + num(c.max_stream_length * 1e3) + " mm must lie in (0, 5000] mm";
  if (c.max_voxels == 0 || c.max_voxels > 50'000'000) return "max_voxels " + std::to_string(c.max_voxels) + " must lie in [1, 50000000]";
  return {};
}

CoverageMap::CoverageMap(const CoverageConfig& config) : cfg_(config) {
  const std::string bad = check_coverage_config(config);
  if (!bad.empty()) throw std::invalid_argument("coverage: " + bad);
  tan_half_ = std::tan(0.5 * cfg_.spread);
  target_ = cfg_.target_dwell;
  over_level_ = cfg_.over_blast_factor * cfg_.target_dwell;
  // A coarse cell at least as wide as the footprint's reach on either side of the spot: the footprint's
  // bounding box (radius + depth around the spot) then meets at most 2 cells per axis.
  const double reach = cfg_.max_stream_length * tan_half_ + cfg_.depth;
  cell_voxels_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(2.0 * reach / cfg_.voxel)));
}

CoverageMap::~CoverageMap() = default;

CoverageLoadReport CoverageMap::load(std::span<const MapPoint> pts) {
  CoverageLoadReport rep;
  rep.points = pts.size();
  size_ = 0;
  blasted_ = over_ = 0;
  blast_seconds_ = 0;
  max_per_step_ = 0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  std::size_t finite = 0;
  for (const MapPoint& p : pts)
    if (p.allFinite()) {
      lo = lo.cwiseMin(p.cast<double>());
      ++finite;
    }
  if (finite == 0) return rep;
  origin_ = lo - Vec3::Constant(0.5 * cfg_.voxel);  // the lowest point half a voxel inside
  struct Binned {
    std::uint64_t cell, key;
    std::uint32_t point;
  };
  std::vector<Binned> bins;
  bins.reserve(finite);
  std::int64_t hi_ijk[3] = {0, 0, 0};
  for (std::size_t n = 0; n < pts.size(); ++n) {
    if (!pts[n].allFinite()) continue;
    std::int64_t g[3];
    for (int a = 0; a < 3; ++a) {
      g[a] = static_cast<std::int64_t>(std::floor((static_cast<double>(pts[n][a]) - origin_[a]) / cfg_.voxel));
      if (g[a] > kKeyMax) {
        rep.status = Status::CapacityExceeded;
        rep.message = "the blast points span more than " + std::to_string(kKeyMax) + " voxels along an axis";
        return rep;
      }
      hi_ijk[a] = std::max(hi_ijk[a], g[a]);
    }
    bins.push_back({0, pack(g[0], g[1], g[2]), static_cast<std::uint32_t>(n)});
  }
  for (int a = 0; a < 3; ++a) cells_[a] = hi_ijk[a] / cell_voxels_ + 1;
  for (Binned& b : bins) {
    const auto i = static_cast<std::int64_t>(b.key >> (2 * kKeyBits)), j = static_cast<std::int64_t>((b.key >> kKeyBits) & kKeyMax),
               k = static_cast<std::int64_t>(b.key & kKeyMax);
    b.cell = cell_key(i / cell_voxels_, j / cell_voxels_, k / cell_voxels_);
  }
  std::sort(bins.begin(), bins.end(), [](const Binned& a, const Binned& b) {
    return a.cell != b.cell ? a.cell < b.cell : (a.key != b.key ? a.key < b.key : a.point < b.point);
  });
  std::size_t voxels = 0;
  for (std::size_t n = 0; n < bins.size(); ++n)
    if (n == 0 || bins[n].key != bins[n - 1].key) ++voxels;
  if (voxels > cfg_.max_voxels) {
    rep.status = Status::CapacityExceeded;
    rep.message = std::to_string(finite) + " blast points make " + std::to_string(voxels) + " coverage voxels of " +
                  std::to_string(static_cast<long>(std::lround(cfg_.voxel * 1e3))) + " mm, more than max_voxels = " + std::to_string(cfg_.max_voxels);
    return rep;
  }
  centres_ = std::make_unique<Vec3[]>(voxels);
  dwell_ = std::make_unique<double[]>(voxels);
  status_ = std::make_unique<std::atomic<std::uint8_t>[]>(voxels);  // value-initialised: Untouched
  ijk_ = std::make_unique<std::int32_t[]>(3 * voxels);
  cell_of_ = std::make_unique<std::uint64_t[]>(voxels);
  voxel_key_ = std::make_unique<std::uint64_t[]>(voxels);
  queue_ = std::make_unique<std::uint32_t[]>(voxels);
  seen_ = std::make_unique<std::uint8_t[]>(voxels);
  std::size_t v = 0;
  for (std::size_t n = 0; n < bins.size();) {
    std::size_t m = n;
    Vec3 sum = Vec3::Zero();
    while (m < bins.size() && bins[m].key == bins[n].key) sum += pts[bins[m++].point].cast<double>();
    centres_[v] = sum / static_cast<double>(m - n);
    dwell_[v] = 0.0;
    status_[v].store(0, std::memory_order_relaxed);
    ijk_[3 * v] = static_cast<std::int32_t>(bins[n].key >> (2 * kKeyBits));
    ijk_[3 * v + 1] = static_cast<std::int32_t>((bins[n].key >> kKeyBits) & kKeyMax);
    ijk_[3 * v + 2] = static_cast<std::int32_t>(bins[n].key & kKeyMax);
    cell_of_[v] = bins[n].cell;
    voxel_key_[v] = bins[n].key;
    ++v;
    n = m;
  }
  size_ = voxels;
  // The step bound: a step meets at most 2×2×2 coarse cells, so 8 × the fullest cell.
  std::size_t fullest = 0;
  for (std::size_t a = 0; a < size_;) {
    std::size_t b = a;
    while (b < size_ && cell_of_[b] == cell_of_[a]) ++b;
    fullest = std::max(fullest, b - a);
    a = b;
  }
  max_per_step_ = std::min(size_, 8 * fullest);
  rep.voxels = size_;
  return rep;
}

void CoverageMap::reset() {
  for (std::size_t v = 0; v < size_; ++v) {
    dwell_[v] = 0.0;
    status_[v].store(0, std::memory_order_relaxed);
  }
  status_changes_.store(status_changes_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  blasted_ = over_ = 0;
  blast_seconds_ = 0;
}

std::uint64_t CoverageMap::cell_key(std::int64_t ci, std::int64_t cj, std::int64_t ck) const {
  return static_cast<std::uint64_t>((ci * cells_[1] + cj) * cells_[2] + ck);
}

bool CoverageMap::find_cell(std::uint64_t key, std::size_t& begin, std::size_t& end) const {
  const std::uint64_t* first = cell_of_.get();
  const std::uint64_t* last = first + size_;
  const std::uint64_t* lo = std::lower_bound(first, last, key);
  if (lo == last || *lo != key) return false;
  begin = static_cast<std::size_t>(lo - first);
  end = static_cast<std::size_t>(std::upper_bound(lo, last, key) - first);
  return true;
}

std::int64_t CoverageMap::find_voxel(std::int64_t i, std::int64_t j, std::int64_t k) const {
  if (i < 0 || j < 0 || k < 0) return -1;
  const std::int64_t ci = i / cell_voxels_, cj = j / cell_voxels_, ck = k / cell_voxels_;
  if (ci >= cells_[0] || cj >= cells_[1] || ck >= cells_[2]) return -1;
  std::size_t s = 0, e = 0;
  if (!find_cell(cell_key(ci, cj, ck), s, e)) return -1;
  const std::uint64_t key = pack(i, j, k);
  const std::uint64_t* first = voxel_key_.get() + s;
  const std::uint64_t* last = voxel_key_.get() + e;
  const std::uint64_t* it = std::lower_bound(first, last, key);
  return it != last && *it == key ? static_cast<std::int64_t>(it - voxel_key_.get()) : -1;
}

void CoverageMap::add_dwell(std::size_t v, double amount) {
  const double before = dwell_[v];
  const double after = before + amount;
  dwell_[v] = after;
  if (before < target_ && after >= target_) ++blasted_;
  if (before <= over_level_ && after > over_level_) ++over_;
  if (!publish_status_) return;
  const auto cls = static_cast<std::uint8_t>(after > over_level_ ? CoverageStatus::OverBlasted
                                              : after >= target_ ? CoverageStatus::Blasted
                                              : after > 0.0      ? CoverageStatus::UnderTarget
                                                                 : CoverageStatus::Untouched);
  // Single writer (the stepping thread): a plain load, and a store only when the class rises.
  if (status_[v].load(std::memory_order_relaxed) != cls) {
    status_[v].store(cls, std::memory_order_relaxed);
    status_changes_.store(status_changes_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
}

CoverageTick CoverageMap::step(const Vec3& spot, const Vec3& direction, double stream_length, bool valve_open, double dt) {
  CoverageTick t;
  if (!valve_open || !cfg_.enabled || size_ == 0) return t;
  if (!spot.allFinite() || !direction.allFinite() || !std::isfinite(stream_length) || !std::isfinite(dt) || dt < 0.0) {
    t.status = Status::NonFiniteInput;
    return t;
  }
  const double len = direction.norm();
  if (!(len > 1e-9) || !(stream_length > 0.0)) {
    t.status = Status::InvalidArgument;
    return t;
  }
  const Vec3 n = direction / len;
  const double r = footprint_radius(stream_length);
  const double amount = dt / (kPi * r * r);  // the blast time spread over the footprint's area (s/m²)
  const Vec3 exit = spot - stream_length * n;
  t.blasting = true;
  t.footprint_radius = r;
  blast_seconds_ += dt;
  // The coarse cells that the footprint's bounding box (radius + depth around the spot) meets: ≤ 2 per
  // axis, since a cell is at least 2·(max radius + depth) wide. A longer stream than configured is
  // clipped to that reach (documented: max_stream_length sizes the cells).
  const double reach = std::min(r, cfg_.max_stream_length * tan_half_) + cfg_.depth;
  std::int64_t c_lo[3], c_hi[3];
  for (int a = 0; a < 3; ++a) {
    const double cell = static_cast<double>(cell_voxels_) * cfg_.voxel;
    c_lo[a] = static_cast<std::int64_t>(std::floor((spot[a] - reach - origin_[a]) / cell));
    c_hi[a] = static_cast<std::int64_t>(std::floor((spot[a] + reach - origin_[a]) / cell));
    c_lo[a] = std::max<std::int64_t>(c_lo[a], 0);
    c_hi[a] = std::min<std::int64_t>(c_hi[a], cells_[a] - 1);
    if (c_hi[a] < c_lo[a]) return t;  // the footprint is outside the blast surface
    c_hi[a] = std::min(c_hi[a], c_lo[a] + 1);
  }
  for (std::int64_t ci = c_lo[0]; ci <= c_hi[0]; ++ci)
    for (std::int64_t cj = c_lo[1]; cj <= c_hi[1]; ++cj)
      for (std::int64_t ck = c_lo[2]; ck <= c_hi[2]; ++ck) {
        std::size_t s = 0, e = 0;
        if (!find_cell(cell_key(ci, cj, ck), s, e)) continue;
        for (std::size_t v = s; v < e; ++v) {
          ++t.visited;
          const Vec3 d = centres_[v] - exit;
          const double along = d.dot(n);
          if (std::fabs(along - stream_length) > cfg_.depth) continue;
          const double radial2 = std::fmax(0.0, d.squaredNorm() - along * along);
          const double cone = along * tan_half_;
          if (radial2 > cone * cone) continue;
          add_dwell(v, amount);
          ++t.voxels_hit;
        }
      }
  return t;
}

double CoverageMap::coverage_fraction() const {
  return size_ ? static_cast<double>(blasted_) / static_cast<double>(size_) : std::numeric_limits<double>::quiet_NaN();
}

CoverageReport CoverageMap::report() const {
  const double inf = std::numeric_limits<double>::infinity();
  return report(Vec3::Constant(-inf), Vec3::Constant(inf));
}

CoverageReport CoverageMap::report(const Vec3& lo, const Vec3& hi) const {
  CoverageReport rep;
  rep.voxel_area = cfg_.voxel * cfg_.voxel;
  auto inside = [&](std::size_t v) {
    const Vec3& c = centres_[v];
    return (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
  };
  for (std::size_t v = 0; v < size_; ++v) {
    seen_[v] = 0;
    if (!inside(v)) {
      seen_[v] = 1;  // not part of the region: never a patch member
      continue;
    }
    ++rep.voxels;
    rep.max_dwell = std::fmax(rep.max_dwell, dwell_[v]);
    if (dwell_[v] >= target_) {
      ++rep.blasted;
      seen_[v] = 1;
    }
    if (dwell_[v] > over_level_) ++rep.over_blasted;
  }
  // The largest 26-connected set of unblasted voxels (breadth first over the voxel grid).
  for (std::size_t start = 0; start < size_; ++start) {
    if (seen_[start]) continue;
    std::size_t head = 0, tail = 0;
    queue_[tail++] = static_cast<std::uint32_t>(start);
    seen_[start] = 1;
    Vec3 sum = Vec3::Zero();
    while (head < tail) {
      const std::uint32_t v = queue_[head++];
      sum += centres_[v];
      const std::int64_t i = ijk_[3 * v], j = ijk_[3 * v + 1], k = ijk_[3 * v + 2];
      for (std::int64_t di = -1; di <= 1; ++di)
        for (std::int64_t dj = -1; dj <= 1; ++dj)
          for (std::int64_t dk = -1; dk <= 1; ++dk) {
            if (di == 0 && dj == 0 && dk == 0) continue;
            const std::int64_t w = find_voxel(i + di, j + dj, k + dk);
            if (w < 0 || seen_[static_cast<std::size_t>(w)]) continue;
            seen_[static_cast<std::size_t>(w)] = 1;
            queue_[tail++] = static_cast<std::uint32_t>(w);
          }
    }
    if (tail > rep.largest_unblasted) {
      rep.largest_unblasted = tail;
      rep.largest_unblasted_centre = sum / static_cast<double>(tail);
    }
  }
  return rep;
}

}  // namespace vf2
