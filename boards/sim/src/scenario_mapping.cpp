// fig-4-12-mapping: the workspace mapping of thesis §4.3 / Fig. 4.12 — the operator traces a rectangle on
// the I-beam web (the beam on the robot's left in the thesis's mock-up) fast enough that the haptic
// workspace enlarges (4.27) and drifts (4.28)/(4.29), pausing at the corners, then holds still.
// Whole SimWorld in lockstep: real drivers, mocks, the control task. Pass: the cursor path is continuous
// (no tick moves the cursor further than a hand could move it), the workspace did enlarge and drift, and
// k_sc is back at its original value once the hand is slow; plus SimWorld's checks (no intrusion, …).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "vf2/boards/sim_world.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::boards {

ScenarioSummary run_fig_4_12_mapping(const ScenarioOptions& opt) {
  using hal::Nanoseconds;
  constexpr Nanoseconds kMs = hal::kNsPerMs;
  constexpr Nanoseconds kS = hal::kNsPerSec;
  // Largest cursor step of one 1 ms tick: 5 mm = 5 m/s of cursor, beyond any hand × k_sc_max here.
  constexpr double kMaxCursorStep_m = 0.005;
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "fig-4-12-mapping";

  const scene::BridgeLayout layout{};
  SimWorld world(opt, scene::default_bridge_cloud(scene::kThesisCloudPoints, opt.seed));
  runtime::AppParams& params = world.params;
  const double k_sc_initial = params.haptic.workspace.k_sc_initial;

  const Nanoseconds homing_end = 600 * kMs, arm = 800 * kMs, enable_at = 1000 * kMs, teleop = 1200 * kMs;
  const Nanoseconds trace_limit = teleop + (opt.quick ? 8 : 20) * kS;
  const Nanoseconds still_for = 2 * kS;  // the hand at rest at the end: the workspace must shrink back

  // The rectangle: 400 × 200 mm on the web, inside the blasting area of the main job.
  haptic::OperatorModelParams op;
  op.seed = opt.seed;
  op.path.kind = haptic::TaskPathKind::PointToPoint;
  op.path.centre_m = Vec3(layout.beam_web_x, layout.raster_center.y() - 0.2, layout.raster_center.z() + 0.1);
  op.path.axis_u = Vec3::UnitY();
  op.path.axis_v = -Vec3::UnitZ();
  op.path.waypoints_uv[0] = Vec3(0.0, 0.0, 0.0);
  op.path.waypoints_uv[1] = Vec3(0.4, 0.0, 0.0);
  op.path.waypoints_uv[2] = Vec3(0.4, 0.2, 0.0);
  op.path.waypoints_uv[3] = Vec3(0.0, 0.2, 0.0);
  op.path.waypoints_uv[4] = Vec3(0.0, 0.0, 0.0);
  op.path.waypoint_count = 5;
  op.path.dwell_s = 0.6;          // slow at the corners: the workspace contracts there
  op.path.width_m = 0.30;         // a coarse positioning task: fast hand (v_pref ≈ 1.5 m/s at the cursor)
  op.speed_factor = 1.0;
  op.max_speed_m_per_s = 2.0;
  op.push_force_N = 20.0;         // a firm hand: the spring's pull slows it only a little
  haptic::OperatorModel operator_model(op);

  bool enable = false, teleop_ran = false, first = true;
  Nanoseconds finished_at = 0;
  double max_step = 0.0, max_k_sc = k_sc_initial, max_origin_shift = 0.0;
  Vec3 last_cursor = Vec3::Zero(), origin0 = Vec3::Zero();
  std::uint64_t fast_ticks = 0;
  world.script = [&](Nanoseconds now) {
    mocks::MockFalcon& falcon = world.board->falcon_mock();
    if (now < homing_end) {
      const double f = static_cast<double>(now) / static_cast<double>(homing_end);
      falcon.set_grip_position(Vec3(0.0, 0.0, 0.04 * std::sin(kPi * f)));
    }
    if (now == arm) world.app->request(runtime::Request::Reset);
    if (now == enable_at) enable = true;
    if (now == teleop) world.app->request(runtime::Request::Teleop);
    if (now >= teleop && finished_at == 0 && world.app->state() == SafetyState::Teleop) {
      teleop_ran = true;
      const haptic::OperatorOutput out = world.operator_step(operator_model);
      if (out.finished) finished_at = now;
    }
    if (teleop_ran && world.app->state() == SafetyState::Teleop) {
      const haptic::WorkspaceState& ws = world.app->haptic_loop().mapper().state();
      if (!first) max_step = std::max(max_step, (ws.cursor_world - last_cursor).norm());
      if (first) origin0 = ws.origin_world;
      first = false;
      last_cursor = ws.cursor_world;
      max_k_sc = std::max(max_k_sc, ws.k_sc);
      max_origin_shift = std::max(max_origin_shift, (ws.origin_world - origin0).norm());
      fast_ticks += ws.fast ? 1u : 0u;
    }
    falcon.set_buttons(enable ? 0x1 : 0x0);
  };
  world.run(trace_limit + still_for, [&](Nanoseconds now) { return finished_at != 0 && now > finished_at + still_for; });
  const double k_sc_end = world.app->haptic_loop().mapper().state().k_sc;
  world.finish(sum);

  if (!teleop_ran) sum.failures.push_back("the controller never reached Teleop");
  if (finished_at == 0) sum.failures.push_back("the operator did not finish the rectangle");
  if (max_step > kMaxCursorStep_m)
    sum.failures.push_back("cursor jumped " + std::to_string(max_step * 1e3) + " mm in one tick (not continuous)");
  if (!(max_k_sc > 1.05 * k_sc_initial)) sum.failures.push_back("the workspace never enlarged (k_sc max " + std::to_string(max_k_sc) + ")");
  if (!(max_origin_shift > 0.01)) sum.failures.push_back("the workspace origin never drifted");
  if (std::abs(k_sc_end - k_sc_initial) > 0.01 * k_sc_initial)
    sum.failures.push_back("k_sc " + std::to_string(k_sc_end) + " not back at " + std::to_string(k_sc_initial) + " when slow");

  const std::string report_path = (std::filesystem::path(opt.out_dir) / "report.md").string();
  if (std::FILE* md = std::fopen(report_path.c_str(), "w")) {
    std::fprintf(md,
                 "# fig-4-12-mapping — workspace enlarging and drifting (thesis §4.3, Fig. 4.12)\n\n"
                 "Rectangle 400 × 200 mm on the I-beam web, fast strokes, %.1f s dwell at the corners, 2 s still at "
                 "the end; whole SimWorld, lockstep 1 kHz.\n\n"
                 "| figure | ours | criterion / thesis |\n|---|---|---|\n"
                 "| largest cursor step in one tick | %.3f mm | ≤ %.0f mm (continuous path) |\n"
                 "| k_sc: initial → largest → end | %.2f → %.2f → %.2f | enlarges when fast, back when slow (Fig. 4.12) |\n"
                 "| largest origin drift | %.1f mm | > 10 mm |\n| ticks in the fast branch | %llu | — |\n"
                 "| intrusions into D_min | %llu | 0 |\n\nResult: **%s**.\n\n"
                 "Plots: haptic_force.png, joints_run.png; the cursor is in telemetry.csv (cursor_world_*).\n",
                 op.path.dwell_s, max_step * 1e3, kMaxCursorStep_m * 1e3, k_sc_initial, max_k_sc, k_sc_end,
                 max_origin_shift * 1e3, static_cast<unsigned long long>(fast_ticks),
                 static_cast<unsigned long long>(sum.intrusions), sum.failures.empty() ? "PASSED" : "FAILED");
    std::fclose(md);
  } else {
    sum.failures.push_back("report.md could not be written");
  }
  std::printf("  k_sc %.2f -> max %.2f -> end %.2f, max cursor step %.3f mm, origin drift %.1f mm\n", k_sc_initial,
              max_k_sc, k_sc_end, max_step * 1e3, max_origin_shift * 1e3);
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  sum.passed = sum.failures.empty();
  return sum;
}

}  // namespace vf2::boards
