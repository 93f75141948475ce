// coverage-raster (issue 20, "Coverage"): PathFollow blasts a selected region of the I-beam web's `blast`
// face along a raster planned from the spot's footprint, and the coverage it reaches is measured.
//
// The bridge scene's cloud with its classes (the web's face toward the robot is `blast`); the control task
// gets a CoverageMap of the blast points (SimWorld::load_coverage). The raster: make_coverage_raster over
// the region, rows at most 2·r·(1 − overlap) apart with r = q7·tan(spread/2) at the stream length the arm
// holds (J7 is not driven in PathFollow: the parked q7), 2 mm in front of the web, the stream normal to it,
// at the speed at which the planned raster's least-exposed point gets the target dwell with a margin (at
// most the PathFollow speed, 35 mm/s). The arm starts parked on the raster's first waypoint.
//
// Measured where the user stands: every tick, the blast-valve bit as the mock safety node last received it
// on the CAN wire, and the spot of the arm as the mock robot reports its joints (FK, J7 the controller's):
// a second CoverageMap of the same points and [coverage] parameters, fed from the wires, gives the
// criterion. Pass: ≥ 95 % of the region's voxels blasted (dwell ≥ target) — `coverage_percent`; the path
// followed to its end; the valve opened. The control task's own coverage (the commanded pose) is reported
// beside it (controller_coverage_percent), as are the largest unblasted patch and the over-blasted share.
// Negative controls: "spacing-wider" (overlap −0.5: rows 3 r apart, wider than the footprint) and
// "valve-gated" (the valve output never opens) must fail "coverage … below 95 %".
// Output beside summary.json: coverage.csv (every blast voxel: centre, dwell, in the region, blasted) for
// the report's plot of the unblasted areas (tools/vf2hil/plots/plot_run.py → coverage.png).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <utility>

#include "scenario_common.hpp"
#include "scenario_figs_support.hpp"
#include "vf2/core/coverage.hpp"
#include "vf2/core/path.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/hil/coverage_raster.hpp"
#include "vf2/hil/sim_world.hpp"

namespace vf2::hil {

namespace {
constexpr double kRequiredPercent = 95.0;

// The least dwell × speed (s/m² · m/s) a point of the region gets from rows `step` apart across `height`
// (rows on both edges), each pass a chord 2·√(r² − d²) of the footprint disc, dwell = chord / (v·π·r²):
// the speed at which the least-exposed point just reaches a dwell D is this / D. Sampled every 0.5 mm.
double least_dwell_speed(double r, double step, double height) {
  const int rows = step > 0.0 ? static_cast<int>(std::lround(height / step)) + 1 : 1;
  double least = std::numeric_limits<double>::infinity();
  for (double z = 0.0; z <= height + 1e-9; z += 0.0005) {
    double chord = 0.0;
    for (int k = 0; k < rows; ++k) {
      const double d = z - k * step;
      if (std::fabs(d) < r) chord += 2.0 * std::sqrt(r * r - d * d);
    }
    least = std::min(least, chord / (kPi * r * r));
  }
  return least;
}

bool write_coverage_csv(const std::string& path, const CoverageMap& m, const Vec3& lo, const Vec3& hi) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "x,y,z,dwell_s_per_m2,in_region,blasted\n");
  for (std::size_t v = 0; v < m.size(); ++v) {
    const Vec3 c = m.voxel_centre(v);
    const bool in = (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
    std::fprintf(f, "%.5f,%.5f,%.5f,%.3f,%d,%d\n", c.x(), c.y(), c.z(), m.dwell(v), in ? 1 : 0,
                 m.dwell(v) >= m.config().target_dwell ? 1 : 0);
  }
  // The footer (as telemetry.csv's): what the columns are measured against.
  std::fprintf(f, "# coverage-raster: every blast voxel (%.0f mm) of the wires' coverage map; target %.1f s/m2; over-blasted above %.1f; "
               "region y %.4f %.4f z %.4f %.4f\n",
               m.config().voxel * 1e3, m.config().target_dwell, m.config().target_dwell * m.config().over_blast_factor, lo.y(), hi.y(),
               lo.z(), hi.z());
  return std::fclose(f) == 0;
}
}  // namespace

ScenarioSummary run_coverage_raster_variant(const ScenarioOptions& opt, const CoverageRasterVariant& variant) {
  using namespace figs;
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "coverage-raster";
  CoverageRasterVariant v = variant;
  const std::string control = negative_control(opt, sum);
  if (control == "spacing-wider") v.overlap = -0.5;
  if (control == "valve-gated") v.valve_allowed = false;

  // 1. The scene with its classes; the blast points.
  const scene::BridgeLayout layout{};
  const scene::Scene sc = scene::default_bridge_scene(layout);
  std::vector<field::MaterialClass> classes;
  const std::vector<MapPoint> cloud = sc.sample(scene::kThesisCloudPoints, opt.seed, classes);
  std::vector<MapPoint> blast;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (classes[i] == field::MaterialClass::Blast) blast.push_back(cloud[i]);

  // 2. The selected region on the web's face (centred on the thesis's blasting area) and its raster.
  runtime::AppParams params = default_app_params();
  params.blast_valve_allowed = v.valve_allowed;
  // Quick: 60 × 170 mm (3 rows 85 mm apart at the arm's q7 ≈ 440 mm, footprint radius ≈ 78 mm; the
  // "spacing-wider" control's 2 rows 170 mm apart, more than the footprint's diameter, leave a strip between).
  const double width = opt.quick ? 0.06 : 0.40, height = opt.quick ? 0.17 : 0.34;
  const Vec3 face = layout.raster_center - Vec3(0.002, 0.0, 0.0);  // 2 mm in front of the web
  const Vec3 corner = face + Vec3(0.0, -width / 2, height / 2);     // top-left as seen from the robot
  const Vec3 region_lo(layout.beam_web_x - 0.03, -width / 2, layout.raster_center.z() - height / 2);
  const Vec3 region_hi(layout.beam_web_x + 0.03, width / 2, layout.raster_center.z() + height / 2);
  const double spread = params.coverage.spread;
  // PathFollow does not drive J7 (PositionOrientation targets): the stream is as long as the arm settles it
  // with the spot on the web. So the arm is parked on the region's corner first, the raster is planned from
  // the footprint at that q7, and the arm is parked again on the raster's first waypoint.
  Targets start;
  start.mode = TargetMode::PositionOrientation;
  start.point = corner;
  start.direction = Vec3::UnitX();
  JointVec parked = settled_pose(params, cloud, start, 4000);
  const double q7 = parked[kJoints - 1];
  std::vector<Waypoint> path(64);
  double spacing = 0.0;
  const std::size_t n = make_coverage_raster(corner, Vec3::UnitY(), -Vec3::UnitZ(), width, height, spread, v.overlap,
                                             Vec3::UnitX(), q7, path.data(), path.size(), &spacing);
  path.resize(n);
  if (n == 0) sum.failures.push_back("the coverage raster could not be made");
  // The speed from the footprint too: the planned raster's (the default overlap's, also under a negative
  // control) least-exposed point reaches the target dwell with a margin (× 0.75: the spot lags the target at
  // the rows' ends), at most the PathFollow speed of the configuration.
  double nominal_step = 0.0;
  {
    std::vector<Waypoint> nominal(64);
    (void)make_coverage_raster(corner, Vec3::UnitY(), -Vec3::UnitZ(), width, height, spread, CoverageRasterVariant{}.overlap,
                               Vec3::UnitX(), q7, nominal.data(), nominal.size(), &nominal_step);
  }
  const double r_planned = q7 * std::tan(0.5 * spread);
  const double speed_for_target = least_dwell_speed(r_planned, nominal_step, height) / params.coverage.target_dwell;
  params.path_speed = std::min(params.path_speed, 0.75 * speed_for_target);
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i].position - path[i - 1].position).norm();

  // 3. The arm parked on the raster's first waypoint, then PathFollow along it.
  if (n > 0) {
    start.point = path.front().position;
    parked = settled_pose(params, cloud, start, 4000);
  }
  params.controller.q_initial = parked;
  const SimBoardParams board = board_parked_at(opt, parked);
  SimWorld world(opt, cloud, params, &board);
  world.load_coverage(blast);
  CoverageMap wires(params.coverage);  // the criterion's own map, fed from the wires
  const CoverageLoadReport lr = wires.load(blast);
  if (lr.status != Status::Ok) sum.failures.push_back("the blast points were refused: " + lr.message);

  PathLegs legs(world, {PathLeg{path, 0}});
  bool finished = false;
  legs.on_leg_end = [&finished](std::size_t, Nanoseconds) { finished = true; };
  std::uint64_t open_ticks = 0, measured_ticks = 0;
  double footprint_max = 0.0, footprint_min = std::numeric_limits<double>::infinity();
  world.script = [&](Nanoseconds now) {
    legs.tick(now);
    // The wires, before this tick's devices and control task run: the valve bit the node last received and
    // the arm's joints as the mock robot last reported them; one tick of dwell for what they show.
    if (now < BringUp{}.first_request) return;
    const mocks::WireSignal& valve = world.board->safety_node().wire_blast_valve();
    const bool open = valve.seen() && valve.level();
    const Pose e = measured_end_effector(world);
    const double stream = world.app->controller().robot().state().q[kJoints - 1];
    const CoverageTick t = wires.step(e.p, e.R.col(2), stream, open, params.dt);
    ++measured_ticks;
    if (t.blasting) {
      ++open_ticks;
      footprint_max = std::max(footprint_max, t.footprint_radius);
      footprint_min = std::min(footprint_min, t.footprint_radius);
    }
  };
  const Nanoseconds limit = BringUp{}.first_request + static_cast<Nanoseconds>((length / params.path_speed + 4.0) * 1e9);
  world.run(limit, [&](Nanoseconds) { return legs.done(); });
  world.finish(sum);
  for (const std::string& f : legs.failures) sum.failures.push_back(f);
  sum.path_length_m = world.app->path().length();
  sum.path_completed_m = world.app->path().current().arc_length;

  // 4. The figures: the region on the wires (the criterion), the controller's own, the whole surface.
  const CoverageReport region = wires.report(region_lo, region_hi);
  const CoverageReport whole = wires.report();
  const CoverageReport ctl = world.coverage->report(region_lo, region_hi);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool measured = region.voxels > 0 && measured_ticks > 0;
  sum.figures.emplace_back("coverage_percent", measured ? region.coverage_percent() : nan);
  sum.figures.emplace_back("controller_coverage_percent", ctl.voxels > 0 ? ctl.coverage_percent() : nan);
  sum.figures.emplace_back("region_voxels", static_cast<double>(region.voxels));
  sum.figures.emplace_back("largest_unblasted_mm2", measured ? region.largest_unblasted_area() * 1e6 : nan);
  sum.figures.emplace_back("over_blast_percent", measured ? region.over_blast_percent() : nan);
  sum.figures.emplace_back("max_dwell_s_per_m2", measured ? region.max_dwell : nan);
  sum.figures.emplace_back("surface_coverage_percent", whole.voxels > 0 ? whole.coverage_percent() : nan);
  sum.figures.emplace_back("blast_voxels", static_cast<double>(wires.size()));
  sum.figures.emplace_back("row_spacing_mm", spacing * 1e3);
  sum.figures.emplace_back("path_speed_mm_s", params.path_speed * 1e3);
  sum.figures.emplace_back("planned_footprint_radius_mm", wires.footprint_radius(q7) * 1e3);
  sum.figures.emplace_back("footprint_radius_min_mm", open_ticks > 0 ? footprint_min * 1e3 : nan);
  sum.figures.emplace_back("footprint_radius_max_mm", open_ticks > 0 ? footprint_max * 1e3 : nan);
  sum.figures.emplace_back("valve_open_ticks", static_cast<double>(open_ticks));
  sum.figures.emplace_back("target_dwell_s_per_m2", params.coverage.target_dwell);
  sum.figures.emplace_back("coverage_visited_max", static_cast<double>(world.app->stats().coverage_visited_max));
  // The control task's coverage is placed by FK of the reported joints; these ticks had no report yet.
  // The control task's whole-surface counts at the end (what the live view's last picture must show).
  sum.figures.emplace_back("controller_blasted_voxels", static_cast<double>(world.coverage->blasted()));
  sum.figures.emplace_back("controller_over_blasted_voxels", static_cast<double>(world.coverage->over_blasted()));
  sum.figures.emplace_back("coverage_commanded_ticks", static_cast<double>(world.app->stats().coverage_commanded_ticks));
  sum.figures.emplace_back("coverage_voxels_per_step_bound", static_cast<double>(world.coverage->max_voxels_per_step()));

  if (!finished) sum.failures.push_back("the raster was not followed to its end");
  if (measured_ticks == 0) sum.failures.push_back("nothing measured on the wires");
  if (region.voxels == 0) sum.failures.push_back("the selected region holds no blast voxel");
  if (open_ticks == 0) sum.failures.push_back("the valve never opened on the wire");
  if (measured && !(region.coverage_percent() >= kRequiredPercent)) {
    char m[240];
    std::snprintf(m, sizeof m,
                  "coverage of the selected region %.1f %% (on the wires) below %.0f %%: %zu of %zu voxels blasted, the largest "
                  "unblasted patch %.0f mm^2 around (%.3f, %.3f, %.3f) m",
                  region.coverage_percent(), kRequiredPercent, region.blasted, region.voxels,
                  region.largest_unblasted_area() * 1e6, region.largest_unblasted_centre.x(),
                  region.largest_unblasted_centre.y(), region.largest_unblasted_centre.z());
    sum.failures.push_back(m);
  }
  if (world.app->stats().coverage_visited_max > world.coverage->max_voxels_per_step())
    sum.failures.push_back("a coverage step visited more voxels than its bound");
  if (sum.overruns > 0) sum.failures.push_back(std::to_string(sum.overruns) + " overrun(s)");
  const std::string csv = (std::filesystem::path(opt.out_dir) / "coverage.csv").string();
  if (!write_coverage_csv(csv, wires, region_lo, region_hi)) sum.failures.push_back("cannot write " + csv);

  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# coverage-raster — PathFollow blasts a selected web region (issue 20)\n\n"
                 "Bridge scene (%zu points, %zu `blast` in %zu voxels of %.0f mm). Region: %.0f × %.0f mm of the web's face "
                 "centred at (%.2f, %.2f, %.2f) m. Raster: rows %.1f mm apart (footprint radius %.1f mm at the parked q7 = %.0f mm, "
                 "spread %.0f°, overlap %.2f), %.0f mm/s, %.2f m. Target dwell %.0f s/m², over-blasted above %.0f s/m².\n\n"
                 "| figure (on the wires: RPDO valve bit, mock robot joints) | value |\n|---|---|\n"
                 "| coverage of the region | **%.1f %%** (pass ≥ %.0f %%) |\n"
                 "| the control task's coverage of the region (commanded pose) | %.1f %% |\n"
                 "| largest unblasted patch in the region | %.0f mm² |\n"
                 "| over-blasted share of the region | %.1f %% |\n"
                 "| valve open | %llu ticks |\n\n"
                 "The unblasted areas: `coverage.png` (from `coverage.csv`).\n\nResult: **%s**.\n",
                 cloud.size(), blast.size(), wires.size(), params.coverage.voxel * 1e3, width * 1e3, height * 1e3,
                 layout.raster_center.x(), layout.raster_center.y(), layout.raster_center.z(), spacing * 1e3,
                 wires.footprint_radius(q7) * 1e3, q7 * 1e3, spread / kDegToRad, v.overlap, params.path_speed * 1e3, length,
                 params.coverage.target_dwell, params.coverage.target_dwell * params.coverage.over_blast_factor,
                 measured ? region.coverage_percent() : nan, kRequiredPercent, ctl.voxels > 0 ? ctl.coverage_percent() : nan,
                 measured ? region.largest_unblasted_area() * 1e6 : nan, measured ? region.over_blast_percent() : nan,
                 static_cast<unsigned long long>(open_ticks), sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

ScenarioSummary run_coverage_raster(const ScenarioOptions& opt) { return run_coverage_raster_variant(opt, {}); }

}  // namespace vf2::hil
