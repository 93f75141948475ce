// Blasting coverage (issue 20): the footprint on a plane, dwell accumulation, the unblasted patch, against
// values worked by hand (core/README.md "Blasting coverage" has the model).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "vf2/core/coverage.hpp"
#include "vf2/core/path.hpp"

using namespace vf2;

namespace {
// A plane x = x0 of points on a 10 mm grid over y, z ∈ [−0.2, 0.2] m: with 10 mm voxels, one point per
// voxel at its centre (the map's origin is half a voxel below the lowest point).
std::vector<MapPoint> plane(double x0) {
  std::vector<MapPoint> pts;
  for (int a = -20; a <= 20; ++a)
    for (int b = -20; b <= 20; ++b) pts.emplace_back(static_cast<float>(x0), static_cast<float>(a * 0.01), static_cast<float>(b * 0.01));
  return pts;
}
CoverageConfig config_10mm() {
  CoverageConfig c;
  c.spread = 20.0 * kDegToRad;
  c.target_dwell = 150.0;
  c.voxel = 0.01;
  c.depth = 0.03;
  c.over_blast_factor = 3.0;
  return c;
}
std::size_t count_dwell_above(const CoverageMap& m, double level) {
  std::size_t n = 0;
  for (std::size_t v = 0; v < m.size(); ++v) n += m.dwell(v) > level ? 1u : 0u;
  return n;
}
}  // namespace

TEST_CASE("Coverage: the footprint on a plane normal to the stream is the disc of radius q7 tan(spread/2)", "[coverage]") {
  CoverageMap m(config_10mm());
  const auto pts = plane(1.0);
  REQUIRE(m.load(pts).status == Status::Ok);
  REQUIRE(m.size() == 41 * 41);
  // q7 = 300 mm, spread 20°: r = 0.3 tan 10° = 52.898 mm. Lattice points (10 mm) with a² + b² ≤ 5.2898² =
  // 27.98: |a| = 0: 11, 1: 11, 2: 9, 3: 9, 4: 7, 5: 3 → 11 + 2(11 + 9 + 9 + 7 + 3) = 89 voxels.
  const CoverageTick t = m.step(Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(t.status == Status::Ok);
  REQUIRE(t.blasting);
  REQUIRE(t.footprint_radius == Approx(0.0528981).epsilon(1e-6));
  REQUIRE(t.voxels_hit == 89);
  REQUIRE(t.visited <= m.max_voxels_per_step());
  // Each receives dt / (π r²) = 0.001 / 0.0087908 m² = 0.113755 s/m².
  for (std::size_t v = 0; v < m.size(); ++v) {
    const Vec3 c = m.voxel_centre(v);
    const bool in = c.y() * c.y() + c.z() * c.z() <= 0.0528981 * 0.0528981;
    REQUIRE(m.dwell(v) == Approx(in ? 0.113755 : 0.0).margin(1e-6));
  }
  // The same spot 30° off the normal: the footprint is an ellipse longer along the tilt, 89 voxels no more.
  CoverageMap tilted(config_10mm());
  REQUIRE(tilted.load(pts).status == Status::Ok);
  const Vec3 n(std::cos(30.0 * kDegToRad), std::sin(30.0 * kDegToRad), 0.0);
  const CoverageTick tt = tilted.step(Vec3(1.0, 0.0, 0.0), n, 0.3, true, 1e-3);
  REQUIRE(tt.voxels_hit > 89);
  double extent_y = 0.0, extent_z = 0.0;
  for (std::size_t v = 0; v < tilted.size(); ++v)
    if (tilted.dwell(v) > 0.0) {
      extent_y = std::fmax(extent_y, std::fabs(tilted.voxel_centre(v).y()));
      extent_z = std::fmax(extent_z, std::fabs(tilted.voxel_centre(v).z()));
    }
  REQUIRE(extent_y > extent_z);
}

TEST_CASE("Coverage: dwell accumulates only while the valve is open and crosses the target on the tick worked by hand", "[coverage]") {
  CoverageMap m(config_10mm());
  REQUIRE(m.load(plane(1.0)).status == Status::Ok);
  // Valve shut: nothing.
  for (int i = 0; i < 5000; ++i) (void)m.step(Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), 0.3, false, 1e-3);
  REQUIRE(count_dwell_above(m, 0.0) == 0);
  REQUIRE(m.blast_seconds() == 0.0);
  // Open: target 150 s/m² at 0.1137549 s/m² per tick → 1318.62 ticks: not yet after 1318, blasted after 1319.
  for (int i = 0; i < 1318; ++i) (void)m.step(Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(m.blasted() == 0);
  (void)m.step(Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(m.blasted() == 89);
  REQUIRE(m.coverage_fraction() == Approx(89.0 / 1681.0));
  REQUIRE(m.over_blasted() == 0);
  // Over-blasted above 3 × 150 = 450 s/m²: after 3955.87 ticks → at tick 3956.
  for (int i = 1319; i < 3955; ++i) (void)m.step(Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(m.over_blasted() == 0);
  (void)m.step(Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(m.over_blasted() == 89);
  REQUIRE(m.blast_seconds() == Approx(3.956));
  const CoverageReport r = m.report();
  REQUIRE(r.voxels == 1681);
  REQUIRE(r.blasted == 89);
  REQUIRE(r.over_blasted == 89);
  REQUIRE(r.coverage_percent() == Approx(100.0 * 89 / 1681));
  // The rest of the plane is one 26-connected unblasted patch: 1681 − 89 voxels of 1 cm².
  REQUIRE(r.largest_unblasted == 1681 - 89);
  REQUIRE(r.largest_unblasted_area() == Approx(0.1592));
  // A region holding only the disc's square core: all blasted, no patch.
  const CoverageReport core = m.report(Vec3(0.9, -0.03, -0.03), Vec3(1.1, 0.03, 0.03));
  REQUIRE(core.voxels == 49);
  REQUIRE(core.coverage_percent() == Approx(100.0));
  REQUIRE(core.largest_unblasted == 0);
  m.reset();
  REQUIRE(m.blasted() == 0);
  REQUIRE(count_dwell_above(m, 0.0) == 0);
}

TEST_CASE("Coverage: a point never in the footprint stays unblasted, and steel behind the spot is not blasted", "[coverage]") {
  CoverageMap m(config_10mm());
  std::vector<MapPoint> pts = plane(1.0);
  const std::vector<MapPoint> behind = plane(1.1);  // a second plate 100 mm behind (depth band ±30 mm)
  pts.insert(pts.end(), behind.begin(), behind.end());
  REQUIRE(m.load(pts).status == Status::Ok);
  for (int i = 0; i < 3000; ++i) (void)m.step(Vec3(1.0, 0.0, 0.0), Vec3::UnitX(), 0.3, true, 1e-3);
  for (std::size_t v = 0; v < m.size(); ++v) {
    const Vec3 c = m.voxel_centre(v);
    if (c.x() > 1.05 || c.y() * c.y() + c.z() * c.z() > 0.06 * 0.06) REQUIRE(m.dwell(v) == 0.0);
  }
  // The patch: the rest of the front plane joined to the whole back plate (100 mm apart: not neighbours) —
  // the back plate alone (1681) is the larger of the two (1592).
  REQUIRE(m.report().largest_unblasted == 1681);
}

TEST_CASE("Coverage: a pass at speed v gives a voxel at offset d the chord's dwell 2 sqrt(r^2 - d^2) / (v pi r^2)", "[coverage]") {
  CoverageMap m(config_10mm());
  REQUIRE(m.load(plane(1.0)).status == Status::Ok);
  const double v = 0.05, dt = 1e-3;
  for (double y = -0.19; y <= 0.19; y += v * dt) (void)m.step(Vec3(1.0, y, 0.0), Vec3::UnitX(), 0.3, true, dt);
  auto dwell_at = [&](double y, double z) {
    for (std::size_t i = 0; i < m.size(); ++i)
      if ((m.voxel_centre(i) - Vec3(1.0, y, z)).norm() < 1e-4) return m.dwell(i);
    return -1.0;
  };
  // d = 0: 2 / (v π r) = 240.70 s/m²; d = 30 mm: 198.24 s/m²; d = 60 mm > r: 0. (dt quantises the chord: ±1 tick.)
  REQUIRE(dwell_at(0.0, 0.0) == Approx(240.70).epsilon(0.005));
  REQUIRE(dwell_at(0.0, 0.03) == Approx(198.24).epsilon(0.005));
  REQUIRE(dwell_at(0.0, 0.06) == 0.0);
}

TEST_CASE("Coverage: bad configuration, bad input and too many voxels are refused with the numbers", "[coverage]") {
  CoverageConfig c = config_10mm();
  c.spread = 0.0;
  REQUIRE(check_coverage_config(c) == "spread 0° must lie in (0°, 170°): the jet is a cone");
  REQUIRE_THROWS_WITH(CoverageMap(c), "coverage: spread 0° must lie in (0°, 170°): the jet is a cone");
  c = config_10mm();
  c.target_dwell = -1.0;
  REQUIRE(check_coverage_config(c) == "target dwell -1 s/m² must be > 0");
  c = config_10mm();
  c.over_blast_factor = 0.5;
  REQUIRE(check_coverage_config(c) == "over-blast factor 0.5 must be > 1 (a multiple of the target dwell)");
  c = config_10mm();
  c.max_voxels = 100;
  CoverageMap small(c);
  const CoverageLoadReport rep = small.load(plane(1.0));
  REQUIRE(rep.status == Status::CapacityExceeded);
  REQUIRE(rep.message == "1681 blast points make 1681 coverage voxels of 10 mm, more than max_voxels = 100");
  REQUIRE(small.size() == 0);
  REQUIRE(std::isnan(small.coverage_fraction()));  // nothing to blast is not 0 %
  CoverageMap m(config_10mm());
  REQUIRE(m.load(plane(1.0)).status == Status::Ok);
  const double nan = std::nan("");
  REQUIRE(m.step(Vec3(nan, 0, 0), Vec3::UnitX(), 0.3, true, 1e-3).status == Status::NonFiniteInput);
  REQUIRE(m.step(Vec3(1, 0, 0), Vec3::Zero(), 0.3, true, 1e-3).status == Status::InvalidArgument);
  REQUIRE(count_dwell_above(m, 0.0) == 0);
}

TEST_CASE("Coverage raster: rows spaced from the footprint, edge rows on the region's edges", "[coverage][path]") {
  // r = 52.898 mm; overlap 0.3 → spacing ≤ 2 r (1 − 0.3) = 74.06 mm; a 300 mm region → ⌈300/74.06⌉ = 5
  // intervals, 6 rows 60 mm apart; rows run r beyond the region at both ends.
  std::array<Waypoint, 64> pts{};
  double spacing = 0.0;
  const std::size_t n = make_coverage_raster(Vec3(1.0, -0.3, 1.2), Vec3::UnitY(), -Vec3::UnitZ(), 0.6, 0.3,
                                             20.0 * kDegToRad, 0.3, Vec3::UnitX(), 0.3, pts.data(), pts.size(), &spacing);
  REQUIRE(n == 12);
  REQUIRE(spacing == Approx(0.06));
  REQUIRE(footprint_row_spacing(0.3, 20.0 * kDegToRad, 0.3) == Approx(0.0740573).epsilon(1e-5));
  REQUIRE((pts[0].position - Vec3(1.0, -0.3 - 0.0528981, 1.2)).norm() < 1e-6);
  REQUIRE((pts[1].position - Vec3(1.0, 0.3 + 0.0528981, 1.2)).norm() < 1e-6);
  REQUIRE((pts[11].position - Vec3(1.0, -0.3 - 0.0528981, 0.9)).norm() < 1e-6);
  REQUIRE(pts[5].stream_length == 0.3);
  // A spacing wider than the footprint is what the generator refuses to make from a bad overlap.
  REQUIRE(make_coverage_raster(Vec3::Zero(), Vec3::UnitY(), -Vec3::UnitZ(), 0.6, 0.3, 20.0 * kDegToRad, 1.0,
                               Vec3::UnitX(), 0.3, pts.data(), pts.size(), &spacing) == 0);
}

namespace {
std::size_t count_status(const CoverageMap& m, CoverageStatus s) {
  std::size_t n = 0;
  for (std::size_t v = 0; v < m.size(); ++v) n += m.status(v) == s ? 1u : 0u;
  return n;
}
}  // namespace

TEST_CASE("Coverage: the view's status bytes follow the dwell classes on the ticks worked by hand, changed only when a class rises", "[coverage]") {
  CoverageMap m(config_10mm());
  REQUIRE(m.load(plane(1.0)).status == Status::Ok);
  REQUIRE(count_status(m, CoverageStatus::Untouched) == 1681);
  REQUIRE(m.status_changes() == 0);
  const Vec3 spot(1.0, 0.0, 0.0);
  // The first open tick: the 89 footprint voxels leave Untouched (one change each), the rest stay.
  (void)m.step(spot, Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(count_status(m, CoverageStatus::UnderTarget) == 89);
  REQUIRE(count_status(m, CoverageStatus::Untouched) == 1681 - 89);
  REQUIRE(m.status_changes() == 89);
  // Ticks 2..1318 raise the dwell but not the class: no change is counted (the bounded-work promise).
  for (int i = 1; i < 1318; ++i) (void)m.step(spot, Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(m.status_changes() == 89);
  REQUIRE(count_status(m, CoverageStatus::Blasted) == 0);
  (void)m.step(spot, Vec3::UnitX(), 0.3, true, 1e-3);  // tick 1319: blasted (as blasted())
  REQUIRE(count_status(m, CoverageStatus::Blasted) == 89);
  REQUIRE(m.status_changes() == 2 * 89);
  for (int i = 1319; i < 3956; ++i) (void)m.step(spot, Vec3::UnitX(), 0.3, true, 1e-3);  // tick 3956: over-blasted
  REQUIRE(count_status(m, CoverageStatus::OverBlasted) == 89);
  REQUIRE(m.over_blasted() == 89);
  REQUIRE(m.status_changes() == 3 * 89);
  // Every status agrees with the dwell the report reads.
  for (std::size_t v = 0; v < m.size(); ++v) {
    const double d = m.dwell(v);
    const CoverageStatus want = d > 450.0 ? CoverageStatus::OverBlasted : d >= 150.0 ? CoverageStatus::Blasted
                                : d > 0.0 ? CoverageStatus::UnderTarget : CoverageStatus::Untouched;
    REQUIRE(m.status(v) == want);
  }
  // reset: every byte back to Untouched, and the change is counted (a reader redraws).
  m.reset();
  REQUIRE(count_status(m, CoverageStatus::Untouched) == 1681);
  REQUIRE(m.status_changes() == 3 * 89 + 1);
  // Negative control: with the bytes switched off (the benchmark's "without") the dwell still counts, the bytes do not.
  m.set_status_publishing(false);
  for (int i = 0; i < 1319; ++i) (void)m.step(spot, Vec3::UnitX(), 0.3, true, 1e-3);
  REQUIRE(m.blasted() == 89);
  REQUIRE(count_status(m, CoverageStatus::Untouched) == 1681);
  REQUIRE(m.status_changes() == 3 * 89 + 1);
}
