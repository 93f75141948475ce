// coverage-raster (issue 20) passes — the PathFollow raster planned from the spot's footprint blasts ≥ 95 %
// of the selected web region, measured on the wires — and its negative control fails it: rows 3 footprint
// radii apart leave a strip that is never in the footprint. (The "valve-gated" control is run by
// `vf2hil run coverage-raster --negative-control valve-gated`; not here, to keep this CTest short.)
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "vf2/hil/coverage_raster.hpp"

#include "scenario_checks.hpp"

namespace {
using namespace vf2::hil;
using testing::figure;
}  // namespace

TEST_CASE("coverage-raster passes: the raster reaches >= 95 % of the selected web region, on the wires", "[sim][coverage][scenario]") {
  ScenarioOptions opt = testing::quick_options("vf2_coverage_raster");
  const ScenarioSummary s = run_coverage_raster_variant(opt, {});
  for (const auto& f : s.failures) UNSCOPED_INFO(f);
  CHECK(s.passed);
  CHECK(figure(s, "coverage_percent") >= 95.0);
  CHECK(figure(s, "region_voxels") > 10);
  CHECK(figure(s, "valve_open_ticks") > 1000);
  // The control task's own coverage (commanded pose) agrees with the wires' within a few percent.
  CHECK(std::abs(figure(s, "controller_coverage_percent") - figure(s, "coverage_percent")) < 5.0);
  // Rows at most 2 r (1 - 0.3) apart, r = q7 tan 10 deg at the parked q7; the 170 mm region in equal steps.
  const double r = figure(s, "planned_footprint_radius_mm");
  CHECK(r > 20.0);
  CHECK(figure(s, "row_spacing_mm") <= 2.0 * r * 0.7 + 1e-6);
  CHECK(figure(s, "footprint_radius_min_mm") > 0.5 * r);  // J7 is not driven in PathFollow: it stays near
  CHECK(figure(s, "footprint_radius_max_mm") < 1.5 * r);
  // Over-blasting is reported, not bounded (quick, seed 1: one voxel of 12 above 3 x target, 940 s/m2, inside
  // the region between two rows, where the hand-worked two-pass dwell is ~680 s/m2: not analysed further).
  CHECK(figure(s, "over_blast_percent") >= 0.0);
  CHECK(figure(s, "max_dwell_s_per_m2") > figure(s, "target_dwell_s_per_m2"));
  CHECK(figure(s, "coverage_visited_max") <= figure(s, "coverage_voxels_per_step_bound"));
  // The report's plot data: every blast voxel with its dwell.
  std::ifstream csv(std::filesystem::path(opt.out_dir) / "coverage.csv");
  std::string header;
  REQUIRE(std::getline(csv, header));
  CHECK(header == "x,y,z,dwell_s_per_m2,in_region,blasted");
}

TEST_CASE("coverage-raster's negative control: rows wider apart than the footprint fail the 95 % criterion", "[sim][coverage][scenario][negative]") {
  ScenarioOptions opt = testing::quick_options("vf2_coverage_raster_wide");
  opt.negative_control = "spacing-wider";
  const ScenarioSummary s = run_coverage_raster_variant(opt, {});
  CHECK(s.negative_control == "spacing-wider");
  REQUIRE_FALSE(s.passed);
  CHECK(testing::has_failure_containing(s, "below 95 %"));
  CHECK(figure(s, "row_spacing_mm") > 2.0 * figure(s, "planned_footprint_radius_mm"));  // wider than the footprint
  CHECK(figure(s, "coverage_percent") < 95.0);
  CHECK(figure(s, "largest_unblasted_mm2") > 1000.0);  // the strip between the two rows
}
