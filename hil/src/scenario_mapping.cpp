// fig-4-12-mapping: the workspace mapping of thesis §4.3 / Figs. 4.12–4.13. The operator moves the
// end-effector from the safe start pose to the I-beam web (the beam on the robot's left in the
// thesis's mock-up; the bridge scene's beam here), traces a rectangle on the web with fast strokes,
// slowing at the corners, then holds still: the haptic workspace enlarges (4.27) and drifts (4.28) on
// the fast strokes and returns to its original size when the hand is slow (Fig. 4.12 b, 4.13).
// Whole SimWorld in lockstep: real drivers, mocks, the control task.
//
// Pass:
//  * the cursor path is continuous — including the re-seat tick on entering Teleop. Bound, from the
//    mapping's kinematics and a hand: the cursor moves only by k_sc·R·Δh (4.25), the drift
//    k_dp·k_sc·R·h_v·dt (4.28), the edge motion k_em·dt (4.29); scaling moves it not at all (about the
//    cursor). With the fastest hand on a Falcon v_hand,max = 1 m/s (a brisk stroke across its 100 mm
//    workspace peaks at ≈ 0.5 m/s), one 1 ms tick may move the cursor at most
//        ((1 + k_dp)·k_sc·v_hand,max + k_em)·dt   (37.6 mm at k_sc 25, 65 mm at k_sc_max 43.5);
//    the broken versions jumped 319 mm (operator teleport) and 129 mm (scatter jump) in one tick;
//  * the operator finishes the rectangle; the workspace enlarged (k_sc > 1.05·k_sc_initial) and
//    drifted (origin moved > 10 mm);
//  * k_sc is back at k_sc_initial (within 0.1 %) once the hand is slow;
//  * k_sc contracts at the specified rate k_sn (4.27) while the hand is slow: over every Teleop tick in the
//    slow branch whose k_sc is still more than |k_sn|·dt above the original (the clamp cannot act there),
//    the measured mean dk_sc/dt is within 5 % of the configured k_sn, over at least 100 such ticks. (This
//    replaces "k_sc never falls below its start", which could not fail: the mapper clamps the contraction at
//    k_sc_initial, so no run could break it. A decrease above the clamp is made by (4.27) alone.)
//    Negative control "k_sn-too-small": the controller is given k_sn/10 while the criterion keeps the
//    specified k_sn — the rate check (and "back at its size") must fail (test_negative_controls.cpp);
//  * SimWorld's checks (no intrusion, no lost telemetry, no refused controller step).
// workspace.csv: the mapping per tick (cursor, origin, k_sc, hand speed, branch) for plot_run.py's
// workspace plots (cursor path, k_sc and cursor speed over time, Fig. 4.12/4.13 style).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include "scenario_common.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {

ScenarioSummary run_fig_4_12_mapping(const ScenarioOptions& opt) {
  using hal::Nanoseconds;
  constexpr Nanoseconds kMs = hal::kNsPerMs;
  constexpr Nanoseconds kS = hal::kNsPerSec;
  constexpr double kHandSpeedMax = 1.0;  // m/s, see the file comment
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "fig-4-12-mapping";

  const scene::BridgeLayout layout{};
  const runtime::AppParams params = default_app_params();  // the specification the run is judged by
  runtime::AppParams given = params;
  if (negative_control(opt, sum) == "k_sn-too-small") given.haptic.workspace.k_sn_per_s /= 10.0;
  SimWorld world(opt, scene::default_bridge_cloud(scene::kThesisCloudPoints, opt.seed), given);
  const haptic::WorkspaceParams& wp = params.haptic.workspace;
  const double k_sc_initial = wp.k_sc_initial;
  const double dt = params.dt;

  const Nanoseconds homing_end = 600 * kMs, arm = 800 * kMs, enable_at = 1000 * kMs, teleop = 1200 * kMs;
  const Nanoseconds trace_limit = teleop + (opt.quick ? 8 : 20) * kS;
  const Nanoseconds still_for = 2 * kS;  // the hand at rest at the end: the workspace must be back

  // The rectangle: 400 × 200 mm on the web (the full run: 600 × 300 mm, the main job's blasting area),
  // traced as fast strokes between dwells at the corners. The operator first moves from the start pose
  // to the first corner (Fig. 4.12 a → b).
  const double width = opt.quick ? 0.4 : 0.6, height = opt.quick ? 0.2 : 0.3;
  haptic::OperatorModelParams op;
  op.seed = opt.seed;
  op.path.kind = haptic::TaskPathKind::PointToPoint;
  op.path.centre_m = Vec3(layout.beam_web_x, layout.raster_center.y() - width / 2, layout.raster_center.z() + height / 2);
  op.path.axis_u = Vec3::UnitY();
  op.path.axis_v = -Vec3::UnitZ();
  op.path.waypoints_uv[0] = Vec3(0.0, 0.0, 0.0);
  op.path.waypoints_uv[1] = Vec3(width, 0.0, 0.0);
  op.path.waypoints_uv[2] = Vec3(width, height, 0.0);
  op.path.waypoints_uv[3] = Vec3(0.0, height, 0.0);
  op.path.waypoints_uv[4] = Vec3(0.0, 0.0, 0.0);
  op.path.waypoint_count = 5;
  op.path.dwell_s = 0.6;     // slow at the corners: the workspace contracts there
  op.path.width_m = 0.15;    // a coarse positioning task: the steering-law speed is high …
  op.xhm.G_x = 1.75;         // … at the §5.4.2 control scale (d_v = 3 m, k_sc = 25)
  op.speed_factor = 2.0;     // 2·1.75·0.15/0.1958 = 2.7 m/s, capped at 2.5 m/s of cursor:
  op.max_speed_m_per_s = 2.5;  // a hand at 2.5/25 = 0.1 m/s, twice v_ht: the fast branch
  op.push_force_N = 20.0;    // a firm hand: the spring's pull slows it only a little
  haptic::OperatorModel operator_model(op);

  const std::string ws_path = (std::filesystem::path(opt.out_dir) / "workspace.csv").string();
  std::FILE* ws_csv = std::fopen(ws_path.c_str(), "w");
  if (ws_csv == nullptr) throw std::runtime_error("fig-4-12-mapping: cannot write " + ws_path);
  std::fprintf(ws_csv,
               "time_ns,state,grip_x_mm,grip_y_mm,grip_z_mm,cursor_x_m,cursor_y_m,cursor_z_m,origin_x_m,origin_y_m,"
               "origin_z_m,k_sc,hand_speed_mps,cursor_speed_mps,fast,edge,ee_x_m,ee_y_m,ee_z_m,cursor_step_mm,"
               "step_bound_mm\n");

  bool enable = false, teleop_ran = false, have_last = false;
  Nanoseconds finished_at = 0, fast_first_at = 0, k_max_at = 0;
  double max_step = 0.0, max_step_ratio = 0.0, max_step_bound = 0.0, max_k_sc = k_sc_initial, min_k_sc = k_sc_initial;
  double max_origin_shift = 0.0, max_hand_speed = 0.0;
  Nanoseconds max_step_at = 0;
  Vec3 last_cursor = Vec3::Zero(), origin0 = Vec3::Zero();
  // The contraction (4.27) measured where the clamp at k_sc_initial cannot act (see the file comment).
  double last_k_sc = k_sc_initial, contraction_sum = 0.0;
  std::uint64_t contraction_ticks = 0;
  std::uint64_t fast_ticks = 0, edge_ticks = 0, teleop_exits = 0;
  SafetyState last_state = SafetyState::Boot;
  bool origin_set = false;
  world.script = [&](Nanoseconds now) {
    mocks::MockFalcon& falcon = world.board->falcon_mock();
    if (now < homing_end) {
      const double f = static_cast<double>(now) / static_cast<double>(homing_end);
      falcon.set_grip_position(Vec3(0.0, 0.0, 0.04 * std::sin(kPi * f)));
    }
    if (now == arm) world.app->request(runtime::Request::Reset);
    if (now == enable_at) enable = true;
    if (now == teleop) world.app->request(runtime::Request::Teleop);
    const SafetyState state = world.app->state();
    if (last_state == SafetyState::Teleop && state != SafetyState::Teleop) ++teleop_exits;
    last_state = state;
    if (now >= teleop && finished_at == 0 && state == SafetyState::Teleop) {
      if (!teleop_ran) operator_model.hold_grip(falcon.grip_position());  // where the hand holds it now
      teleop_ran = true;
      const haptic::OperatorOutput out = world.operator_step(operator_model);
      if (out.finished) finished_at = now;
    }
    falcon.set_buttons(enable ? 0x1 : 0x0);
  };
  // What the mapping did in the tick just run (after the control task's tick).
  auto observe = [&](Nanoseconds now) {
    if (now < teleop - 100 * kMs) return;
    const haptic::WorkspaceState& ws = world.app->haptic_loop().mapper().state();
    const SafetyState state = world.app->state();
    const double step = have_last ? (ws.cursor_world - last_cursor).norm() : 0.0;
    const double bound = ((1.0 + wp.k_dp) * ws.k_sc * kHandSpeedMax + wp.k_em_m_per_s) * dt;
    if (have_last && step / bound > max_step_ratio) {
      max_step_ratio = step / bound;
      max_step = step;
      max_step_bound = bound;
      max_step_at = now;
    }
    have_last = true;
    last_cursor = ws.cursor_world;
    if (state == SafetyState::Teleop) {
      if (!origin_set) origin0 = ws.origin_world;  // the origin the first Teleop tick seated
      origin_set = true;
      if (ws.k_sc > max_k_sc) {
        max_k_sc = ws.k_sc;
        k_max_at = now;
      }
      min_k_sc = std::min(min_k_sc, ws.k_sc);
      if (wp.scaling_enabled && !ws.fast && last_k_sc > k_sc_initial + std::abs(wp.k_sn_per_s) * dt) {
        contraction_sum += ws.k_sc - last_k_sc;
        ++contraction_ticks;
      }
      max_origin_shift = std::max(max_origin_shift, (ws.origin_world - origin0).norm());
      max_hand_speed = std::max(max_hand_speed, ws.hand_velocity.norm());
      if (ws.fast && fast_ticks == 0) fast_first_at = now;
      fast_ticks += ws.fast ? 1u : 0u;
      edge_ticks += ws.edge_active ? 1u : 0u;
    }
    last_k_sc = ws.k_sc;  // (after the contraction above compared against it)
    const Vec3 g = world.board->falcon_mock().grip_position() * 1e3;
    const Vec3 ee = world.app->controller().frames()[params.controller.model.end_effector_frame].p;
    const double cursor_speed = (ws.cursor_velocity_world * (ws.fast && wp.drifting_enabled ? 1.0 + wp.k_dp : 1.0)).norm();
    std::fprintf(ws_csv, "%lld,%s,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.4f,%d,%d,%.5f,%.5f,%.5f,%.4f,%.3f\n",
                 static_cast<long long>(now), to_string(state), g.x(), g.y(), g.z(), ws.cursor_world.x(),
                 ws.cursor_world.y(), ws.cursor_world.z(), ws.origin_world.x(), ws.origin_world.y(),
                 ws.origin_world.z(), ws.k_sc, ws.hand_velocity.norm(), cursor_speed, ws.fast ? 1 : 0,
                 ws.edge_active ? 1 : 0, ee.x(), ee.y(), ee.z(), step * 1e3, bound * 1e3);
  };
  world.run(trace_limit + still_for, [&](Nanoseconds now) {
    observe(now);
    return finished_at != 0 && now > finished_at + still_for;
  });
  const double k_sc_end = world.app->haptic_loop().mapper().state().k_sc;
  const bool ws_ok = std::fclose(ws_csv) == 0;
  world.finish(sum);
  // The figures in summary.json (the README is written from them).
  sum.figures.emplace_back("k_sc_initial", k_sc_initial);
  sum.figures.emplace_back("k_sc_max", max_k_sc);
  sum.figures.emplace_back("k_sc_min", min_k_sc);
  sum.figures.emplace_back("k_sc_end", k_sc_end);
  sum.figures.emplace_back("max_cursor_step_mm", max_step * 1e3);
  sum.figures.emplace_back("max_cursor_step_bound_mm", max_step_bound * 1e3);
  sum.figures.emplace_back("max_origin_drift_mm", max_origin_shift * 1e3);

  char buf[256];
  if (!ws_ok) sum.failures.push_back("workspace.csv could not be written");
  if (!teleop_ran) sum.failures.push_back("the controller never reached Teleop");
  if (teleop_exits > 0) sum.failures.push_back("the controller left Teleop " + std::to_string(teleop_exits) + " time(s)");
  if (finished_at == 0) sum.failures.push_back("the operator did not finish the rectangle");
  if (max_step_ratio > 1.0) {
    std::snprintf(buf, sizeof buf, "cursor jumped %.2f mm in one tick at %.3f s (bound %.2f mm: not continuous)",
                  max_step * 1e3, static_cast<double>(max_step_at) * 1e-9, max_step_bound * 1e3);
    sum.failures.push_back(buf);
  }
  if (!(max_k_sc > 1.05 * k_sc_initial)) {
    std::snprintf(buf, sizeof buf, "the workspace never enlarged (k_sc max %.3f, initial %.3f)", max_k_sc, k_sc_initial);
    sum.failures.push_back(buf);
  }
  if (!(max_origin_shift > 0.01)) sum.failures.push_back("the workspace origin never drifted");
  if (std::abs(k_sc_end - k_sc_initial) > 1e-3 * k_sc_initial) {
    std::snprintf(buf, sizeof buf, "k_sc %.4f not back at %.4f when slow", k_sc_end, k_sc_initial);
    sum.failures.push_back(buf);
  }
  const double contraction_rate =
      contraction_ticks > 0 ? contraction_sum / (static_cast<double>(contraction_ticks) * dt) : std::nan("");
  sum.figures.emplace_back("k_sc_contraction_rate_per_s", contraction_rate);
  sum.figures.emplace_back("k_sc_contraction_ticks", static_cast<double>(contraction_ticks));
  if (contraction_ticks < 100) {
    std::snprintf(buf, sizeof buf, "k_sc contracted above its original size on only %llu slow tick(s), 100 needed",
                  static_cast<unsigned long long>(contraction_ticks));
    sum.failures.push_back(buf);
  } else if (std::abs(contraction_rate - wp.k_sn_per_s) > 0.05 * std::abs(wp.k_sn_per_s)) {
    std::snprintf(buf, sizeof buf, "k_sc contracted at %.3f /s while slow, not at k_sn = %.3f /s (4.27, within 5 %%)",
                  contraction_rate, wp.k_sn_per_s);
    sum.failures.push_back(buf);
  }

  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# fig-4-12-mapping — workspace enlarging and drifting (thesis §4.3, Figs. 4.12, 4.13)\n\n"
                 "Start pose → I-beam web, then a rectangle %.0f × %.0f mm on the web, fast strokes (cursor ≤ %.1f m/s), "
                 "%.1f s dwell at the corners, 2 s still at the end; whole SimWorld, lockstep 1 kHz. Workspace "
                 "defaults: k_sc %.1f (range %.1f–%.1f), k_sp %.0f /m, k_sn %.0f /s, v_ht %.3f m/s, k_dp %.2f, "
                 "k_em %.2f m/s.\n\n"
                 "| figure | ours | criterion / thesis |\n|---|---|---|\n"
                 "| largest cursor step in one tick (incl. the Teleop re-seat) | %.3f mm at %.3f s (%.0f %% of its bound) | "
                 "≤ ((1 + k_dp)·k_sc·1 m/s + k_em)·1 ms = %.1f mm there |\n"
                 "| largest hand speed (filtered) | %.3f m/s | v_ht = %.3f m/s |\n"
                 "| k_sc: initial → largest (at) → smallest → end | %.3f → %.3f (%.3f s) → %.3f → %.3f | enlarges when "
                 "fast, back to the original size when slow (Fig. 4.12 b, 4.13) |\n"
                 "| k_sc contraction while slow, above the original (4.27) | %.3f /s over %llu ticks | k_sn = %.3f /s "
                 "± 5 %%, ≥ 100 ticks |\n"
                 "| first fast tick | %.3f s | Fig. 4.13 a |\n"
                 "| largest origin drift | %.1f mm | > 10 mm |\n"
                 "| ticks in the fast branch / at the edge (4.29) | %llu / %llu | — |\n"
                 "| operator finished the rectangle | %s | yes |\n"
                 "| intrusions into D_min | %llu | 0 |\n\nResult: **%s**.\n\n"
                 "Plots: workspace_path.png (cursor, origin and end-effector on the web, Fig. 4.12 style), "
                 "workspace_k_sc.png (k_sc and the cursor speed over time, Fig. 4.13 style), haptic_force.png, "
                 "joints_run.png. Data: workspace.csv (per tick), telemetry.csv.\n",
                 width * 1e3, height * 1e3, op.max_speed_m_per_s, op.path.dwell_s, k_sc_initial, wp.k_sc_min,
                 wp.k_sc_max, wp.k_sp_per_m, wp.k_sn_per_s, wp.v_ht_m_per_s, wp.k_dp, wp.k_em_m_per_s, max_step * 1e3,
                 static_cast<double>(max_step_at) * 1e-9, max_step_ratio * 100, max_step_bound * 1e3, max_hand_speed,
                 wp.v_ht_m_per_s, k_sc_initial, max_k_sc, static_cast<double>(k_max_at) * 1e-9, min_k_sc, k_sc_end,
                 contraction_rate, static_cast<unsigned long long>(contraction_ticks), wp.k_sn_per_s,
                 static_cast<double>(fast_first_at) * 1e-9, max_origin_shift * 1e3,
                 static_cast<unsigned long long>(fast_ticks), static_cast<unsigned long long>(edge_ticks),
                 finished_at != 0 ? "yes" : "no", static_cast<unsigned long long>(sum.intrusions),
                 sum.failures.empty() ? "PASSED" : "FAILED");
  }
  std::printf("  k_sc %.2f -> max %.3f (%.3f s) -> end %.4f (min %.4f); contraction %.3f /s over %llu slow ticks (k_sn %.3f); max cursor step %.3f mm (bound %.1f mm); hand "
              "max %.3f m/s; origin drift %.1f mm; fast ticks %llu; finished at %.3f s\n",
              k_sc_initial, max_k_sc, static_cast<double>(k_max_at) * 1e-9, k_sc_end, min_k_sc, contraction_rate,
              static_cast<unsigned long long>(contraction_ticks), wp.k_sn_per_s, max_step * 1e3,
              max_step_bound * 1e3, max_hand_speed, max_origin_shift * 1e3, static_cast<unsigned long long>(fast_ticks),
              static_cast<double>(finished_at) * 1e-9);
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
