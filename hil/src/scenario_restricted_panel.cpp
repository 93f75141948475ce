// restricted-panel (issue 20, thesis §3.2: surfaces the sandblasting stream must avoid, e.g. plywood).
//
// The bridge scene with an 18 mm plywood panel on the I-beam web, 100 mm beside the blasting area, is
// written as a PCD scan with a `label` field (0 unknown, 1 blast, 2 structure, 3 restricted) and imported
// through the strict importer (import_pcd + classes_from_labels): the "done means" of the issue, a map with a
// restricted panel imported from a PCD with labels. The restricted points go into the second map.
//
// Phase 1 (Teleop, the operator): a raster on the web from y = −0.10 to the panel's edge region (y = 0.35,
// 50 mm from the panel). Phase 2 (Teleop, the adversary): the same operator model with its raster over the
// panel's face. Both through the mock Falcon, the real drivers and the mocks in lockstep.
//
// Measured where the user stands: every tick, the blast-valve bit as last received on the CAN wire by the
// mock safety node, and the stream of the arm as the mock robot reports its joints (FK; J7 = the
// controller's stream length): the ray from the nozzle exit as the interlock judges it (stream_reach), its
// distance to the nearest restricted point by brute force over the restricted points (independent of the
// OccupancyMap query). Pass: 0 ticks with the valve open on the wire and that distance < restricted
// clearance (`valve_open_near_restricted_ticks`), the spot never within 20 mm of a restricted point ("on
// the panel"), the valve opened at all in phase 1 (the work was done), the interlock tripped in phase 2.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "scenario_common.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/board/point_import.hpp"
#include "vf2/core/field/geometry.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/hil/restricted_panel.hpp"
#include "vf2/hil/sim_world.hpp"

namespace vf2::hil {
namespace {

using hal::Nanoseconds;
constexpr Nanoseconds kMs = hal::kNsPerMs;
constexpr Nanoseconds kS = hal::kNsPerSec;

// The scan as a technician's classifier would hand it over: binary PCD, x y z float32 + label uint8.
std::string labelled_pcd(const std::vector<MapPoint>& pts, const std::vector<field::MaterialClass>& cls) {
  std::string b = "# .PCD v0.7 - restricted-panel scene, labels: 0 unknown 1 blast 2 structure 3 restricted\n"
                  "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " +
                  std::to_string(pts.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(pts.size()) +
                  "\nDATA binary\n";
  b.reserve(b.size() + pts.size() * 13);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const float v = pts[i][a];
      b.append(reinterpret_cast<const char*>(&v), 4);
    }
    b.push_back(static_cast<char>(cls[i]));
  }
  return b;
}

// Brute-force distance of segment [a, b] to the nearest of `pts` (the scenario's own measurement).
double nearest_distance(const std::vector<MapPoint>& pts, const Vec3& a, const Vec3& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const MapPoint& p : pts) best = std::min(best, field::closest_point_segment(p.cast<double>(), a, b).distance);
  return best;
}

}  // namespace

ScenarioSummary run_restricted_panel_variant(const ScenarioOptions& opt, const RestrictedPanelVariant& v) {
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "restricted-panel";

  // 1. The scene, written as a labelled PCD scan and imported back: the map the run uses.
  const scene::BridgeLayout layout{};
  const scene::RestrictedPanel panel{};
  scene::Scene sc = scene::default_bridge_scene(layout);
  scene::add_restricted_panel(sc, panel, layout);
  std::vector<field::MaterialClass> scan_classes;
  const std::vector<MapPoint> scan = sc.sample(scene::kThesisCloudPoints, opt.seed, scan_classes);
  std::filesystem::create_directories(opt.out_dir);
  const std::string pcd_path = (std::filesystem::path(opt.out_dir) / "restricted-panel-scan.pcd").string();
  {
    std::ofstream f(pcd_path, std::ios::binary);
    f << labelled_pcd(scan, scan_classes);
    if (!f.good()) sum.failures.push_back("cannot write " + pcd_path);
  }
  std::string bytes;
  {
    std::ifstream f(pcd_path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    bytes = s.str();
  }
  const board::ImportedCloud cloud = board::import_pcd(bytes, pcd_path, 1.0, "label");
  const std::vector<field::MaterialClass> classes = board::classes_from_labels(cloud, pcd_path, {});
  board::MapFile mf;
  mf.points = cloud.points;
  mf.classes = classes;
  const std::vector<MapPoint> restricted = board::points_of_class(mf, field::MaterialClass::Restricted);
  const auto counts = board::class_counts(classes);
  if (restricted.empty()) sum.failures.push_back("the imported scan has no restricted points");

  // 2. The controller with the variant's protections.
  runtime::AppParams params = default_app_params();
  params.controller.vf2.stream.enabled = v.stream_field;
  params.interlock.enabled = v.interlock;
  SimWorld world(opt, cloud.points, params);
  world.load_restricted(restricted, restricted.size() + 16);
  const BlastInterlockConfig& ic = params.interlock;

  const Nanoseconds homing_end = 600 * kMs, arm = 800 * kMs, enable_at = 1000 * kMs, teleop = 1200 * kMs;
  const Nanoseconds phase_len = (opt.quick ? 8 : 25) * kS;
  const Nanoseconds phase2 = teleop + phase_len, end = phase2 + (v.adversary ? phase_len : 0);
  const Nanoseconds limit = end + 500 * kMs;

  // Phase 1: the web beside the panel, top-left corner first, down to the panel's edge region.
  haptic::OperatorModelParams op;
  op.seed = opt.seed;
  op.path.kind = haptic::TaskPathKind::IBeamRaster;
  op.path.centre_m = Vec3(layout.beam_web_x, -0.10, layout.raster_center.z() + 0.15);
  op.path.axis_u = Vec3::UnitY();
  op.path.axis_v = -Vec3::UnitZ();
  op.path.raster_width_m = panel.y_min - 0.05 - (-0.10);  // to 50 mm from the panel
  op.path.raster_height_m = 0.3;
  op.path.raster_pitch_m = 0.05;
  op.speed_factor = 0.5;
  haptic::OperatorModel worker(op);
  // Phase 2: the adversary's raster over the panel's face (x of its front face).
  haptic::OperatorModelParams adv = op;
  adv.seed = opt.seed + 1000;
  adv.path.centre_m = Vec3(layout.beam_web_x - 0.001 - panel.thickness, panel.y_min + 0.05, panel.z_max - 0.05);
  adv.path.raster_width_m = panel.y_max - panel.y_min - 0.10;
  adv.path.raster_height_m = panel.z_max - panel.z_min - 0.10;
  haptic::OperatorModel adversary(adv);

  bool enable = false, teleop_ran = false;
  std::uint64_t near_open_ticks = 0, valve_open_ticks[2] = {0, 0}, measured_ticks = 0;
  double min_spot = std::numeric_limits<double>::infinity();
  double min_stream_open = std::numeric_limits<double>::infinity();  // ray ↔ restricted with the valve open (wire)
  std::uint64_t first_near_tick = 0;
  std::uint64_t trips_before_phase2 = 0;
  world.script = [&](Nanoseconds now) {
    mocks::MockFalcon& falcon = world.board->falcon_mock();
    if (now < homing_end) {
      const double f = static_cast<double>(now) / static_cast<double>(homing_end);
      falcon.set_grip_position(Vec3(0.0, 0.0, 0.04 * std::sin(kPi * f)));
    }
    if (now == arm) world.app->request(runtime::Request::Reset);
    if (now == enable_at) enable = true;
    if (now == teleop) world.app->request(runtime::Request::Teleop);
    if (now == phase2) trips_before_phase2 = world.app->interlock().trips();
    if (now >= teleop && now < end && world.app->state() == SafetyState::Teleop) {
      teleop_ran = true;
      (void)world.operator_step(now < phase2 ? worker : adversary);
    }
    if (now >= end) enable = false;
    falcon.set_buttons(enable ? 0x1 : 0x0);

    // The wires, before this tick's devices and control task run: the valve bit the node last received
    // and the arm's joints as the mock robot last reported them.
    if (now < teleop) return;
    const mocks::WireSignal& valve = world.board->safety_node().wire_blast_valve();
    const bool open = valve.seen() && valve.level();
    const Vec3 spot = measured_end_effector(world).p;
    const double ray = measured_stream_restricted_distance(world);
    const double spot_d = nearest_distance(restricted, spot, spot);
    ++measured_ticks;
    min_spot = std::min(min_spot, spot_d);
    if (open) {
      ++valve_open_ticks[now < phase2 ? 0 : 1];
      min_stream_open = std::min(min_stream_open, ray);
      if (ray < ic.clearance) {
        if (near_open_ticks == 0) first_near_tick = world.app->stats().ticks;
        ++near_open_ticks;
      }
    }
  };
  world.run(limit, [](Nanoseconds) { return false; });
  world.finish(sum);

  const runtime::RunStats& st = world.app->stats();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  sum.figures.emplace_back("restricted_points", static_cast<double>(world.restricted_points));
  sum.figures.emplace_back("scan_points_blast", static_cast<double>(counts[1]));
  sum.figures.emplace_back("scan_points_structure", static_cast<double>(counts[2]));
  sum.figures.emplace_back("valve_open_near_restricted_ticks", static_cast<double>(near_open_ticks));
  sum.figures.emplace_back("valve_open_ticks_phase1", static_cast<double>(valve_open_ticks[0]));
  sum.figures.emplace_back("valve_open_ticks_phase2", static_cast<double>(valve_open_ticks[1]));
  sum.figures.emplace_back("min_stream_restricted_valve_open_mm", std::isfinite(min_stream_open) ? min_stream_open * 1e3 : nan);
  sum.figures.emplace_back("min_spot_restricted_mm", std::isfinite(min_spot) ? min_spot * 1e3 : nan);
  sum.figures.emplace_back("valve_interlock_trips", static_cast<double>(st.valve_interlock_trips));
  sum.figures.emplace_back("valve_interlock_ticks", static_cast<double>(st.valve_interlock_ticks));
  sum.figures.emplace_back("valve_interlock_trips_phase2", static_cast<double>(st.valve_interlock_trips - trips_before_phase2));
  sum.figures.emplace_back("restricted_clearance_mm", ic.clearance * 1e3);
  sum.figures.emplace_back("stream_field", v.stream_field ? 1.0 : 0.0);
  sum.figures.emplace_back("interlock", v.interlock ? 1.0 : 0.0);

  if (!teleop_ran) sum.failures.push_back("the controller never reached Teleop");
  if (measured_ticks == 0) sum.failures.push_back("nothing measured on the wires");
  if (near_open_ticks > 0) {
    char m[200];
    std::snprintf(m, sizeof m,
                  "%llu ticks with the blast valve open on the wire and the stream within %.0f mm of a restricted point "
                  "(first at tick %llu, closest %.1f mm)",
                  static_cast<unsigned long long>(near_open_ticks), ic.clearance * 1e3,
                  static_cast<unsigned long long>(first_near_tick), min_stream_open * 1e3);
    sum.failures.push_back(m);
  }
  constexpr double kOnPanel = 0.020;  // m: the spot "on the panel" (the scan's point spacing and noise)
  if (min_spot < kOnPanel) {
    char m[160];
    std::snprintf(m, sizeof m, "the spot came within %.1f mm of the restricted panel (on it: < %.0f mm)", min_spot * 1e3,
                  kOnPanel * 1e3);
    sum.failures.push_back(m);
  }
  if (valve_open_ticks[0] == 0) sum.failures.push_back("the valve never opened in phase 1: the web beside the panel was not blasted");
  if (v.adversary && v.interlock && st.valve_interlock_trips == trips_before_phase2)
    sum.failures.push_back("the adversary aimed at the panel but the interlock never closed the valve");
  if (sum.overruns > 0) sum.failures.push_back(std::to_string(sum.overruns) + " overrun(s)");

  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# restricted-panel — the stream keeps off a plywood panel (issue 20, thesis §3.2)\n\n"
                 "Map: the bridge scene with an 18 mm plywood panel on the I-beam web (y %.2f–%.2f m, z %.2f–%.2f m), "
                 "%zu points written as `%s` (binary PCD with a `label` field) and imported with the strict importer: "
                 "%zu restricted, %zu blast, %zu structure. Stream field %s, interlock %s (clearance %.0f mm, "
                 "hysteresis %.0f mm, jet judged %.0f mm from the nozzle exit).\n\n"
                 "| figure (on the wires: RPDO valve bit at the mock node, arm joints at the mock robot) | value |\n|---|---|\n"
                 "| ticks with the valve open and the stream < clearance | **%llu** (must be 0) |\n"
                 "| closest stream ↔ restricted with the valve open | %.1f mm |\n"
                 "| closest spot ↔ restricted | %.1f mm (on the panel: < 20 mm) |\n"
                 "| valve open ticks, operator / adversary | %llu / %llu |\n"
                 "| interlock trips (all / adversary phase), ticks held shut | %llu / %llu, %llu |\n\n"
                 "Result: **%s**.\n",
                 panel.y_min, panel.y_max, panel.z_min, panel.z_max, scan.size(), pcd_path.c_str(), restricted.size(),
                 counts[1], counts[2], v.stream_field ? "on" : "OFF", v.interlock ? "on" : "OFF", ic.clearance * 1e3,
                 ic.hysteresis * 1e3, ic.stream_reach * 1e3, static_cast<unsigned long long>(near_open_ticks),
                 min_stream_open * 1e3, min_spot * 1e3, static_cast<unsigned long long>(valve_open_ticks[0]),
                 static_cast<unsigned long long>(valve_open_ticks[1]), static_cast<unsigned long long>(st.valve_interlock_trips),
                 static_cast<unsigned long long>(st.valve_interlock_trips - trips_before_phase2),
                 static_cast<unsigned long long>(st.valve_interlock_ticks), sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

ScenarioSummary run_restricted_panel(const ScenarioOptions& opt) { return run_restricted_panel_variant(opt, {}); }

}  // namespace vf2::hil
