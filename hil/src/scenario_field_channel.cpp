// field-channel: the Sydney Harbour Bridge channel-section field test (thesis §4.5.4, Figs. 4.32–4.35)
// in the generated bridge scene's channel section. The simulated operator homes the Falcon, arms, and
// blasts a raster at the channel's top corner (into the deck and the top flange) in Teleop, through the real drivers and the
// mocks in lockstep (1 kHz), with the full VF² controller keeping the nozzle out of every D_min.
// Reported beside the thesis: the haptic-force range (thesis 0.2–0.8 kgf) and the mean end-effector
// speed (thesis ≈ 0.27 m/s). Pass: no intrusion into any D_min, no overrun (and SimWorld's checks).
// Negative control (issue 16) "no-environment-field": K_f = 0, the same operator. It must fail the
// no-intrusion criterion: the operator's raster reaches into the deck and the top flange (below), so without
// the field the arm goes into the steel (tests/boards_sim/test_negative_controls.cpp).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "scenario_common.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {

ScenarioSummary run_field_channel(const ScenarioOptions& opt) {
  using hal::Nanoseconds;
  constexpr Nanoseconds kMs = hal::kNsPerMs;
  constexpr Nanoseconds kS = hal::kNsPerSec;
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "field-channel";

  const scene::BridgeLayout layout{};
  const std::string control = negative_control(opt, sum);
  runtime::AppParams params = default_app_params();
  if (!control.empty()) params.controller.vf2.k_f = 0.0;  // the environment's repulsive field off (bypassing the validator)
  SimWorld world(opt, scene::default_bridge_cloud(scene::kThesisCloudPoints, opt.seed), params);

  const Nanoseconds homing_end = 600 * kMs, arm = 800 * kMs, enable_at = 1000 * kMs, teleop = 1200 * kMs;
  const Nanoseconds teleop_end = teleop + (opt.quick ? 6 : 30) * kS;
  const Nanoseconds limit = teleop_end + 500 * kMs;

  // The channel's web faces the robot (+y) at y = channel_y, 300 mm high under the deck, flanges
  // 100 mm deep top and bottom. The operator works the top corner: a 600 mm × 100 mm raster in the plane of
  // the flanges' edges (channel_y + 100 mm), 300 mm above the web's mid-height — 200 mm up INTO the deck
  // and the top flange: the cursor goes into the steel, and only the field keeps the arm out (issue 16: with
  // the raster mid-web the arm never came within 110 mm of D_min, with or without the field). Measured
  // (quick, 2026-12-21): minimum clearance 49.5 mm with the field; with K_f = 0 −28.8 mm, 871 ticks inside D_min.
  const double web_bottom = layout.ceiling_z - 0.30;
  haptic::OperatorModelParams op;
  op.seed = opt.seed;
  op.path.kind = haptic::TaskPathKind::IBeamRaster;
  op.path.centre_m = Vec3(-0.3, layout.channel_y + 0.10, web_bottom + 0.50);
  op.path.axis_u = Vec3::UnitX();
  op.path.axis_v = -Vec3::UnitZ();
  op.path.raster_width_m = 0.6;
  op.path.raster_height_m = 0.1;
  op.path.raster_pitch_m = 0.05;
  op.speed_factor = 0.5;
  haptic::OperatorModel operator_model(op);

  bool enable = false;
  bool teleop_ran = false;
  world.script = [&](Nanoseconds now) {
    mocks::MockFalcon& falcon = world.board->falcon_mock();
    if (now < homing_end) {  // pull the grip out past the index marks and back
      const double f = static_cast<double>(now) / static_cast<double>(homing_end);
      falcon.set_grip_position(Vec3(0.0, 0.0, 0.04 * std::sin(kPi * f)));
    }
    if (now == arm) world.app->request(runtime::Request::Reset);
    if (now == enable_at) enable = true;
    if (now == teleop) world.app->request(runtime::Request::Teleop);
    if (now >= teleop && now < teleop_end && world.app->state() == SafetyState::Teleop) {
      teleop_ran = true;
      (void)world.operator_step(operator_model);
    }
    if (now >= teleop_end) enable = false;  // let go: Hold
    falcon.set_buttons(enable ? 0x1 : 0x0);
  };
  world.run(limit, [](Nanoseconds) { return false; });
  world.finish(sum);

  if (!teleop_ran) sum.failures.push_back("the controller never reached Teleop");
  if (sum.overruns > 0) sum.failures.push_back(std::to_string(sum.overruns) + " overrun(s)");
  // (intrusions, lost telemetry and refused steps are added by SimWorld::finish)

  constexpr double kKgf = 9.80665;
  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# field-channel — channel-section field test (thesis §4.5.4, Figs. 4.32–4.35)\n\n"
                 "Generated bridge scene (%zu points), raster 600 × 100 mm at the channel's top corner, reaching 200 mm "
                 "into the deck and the top flange (the field keeps the arm out), "
                 "simulated operator through the mock Falcon, %.1f s of Teleop, lockstep 1 kHz.\n\n"
                 "| figure | ours | thesis |\n|---|---|---|\n"
                 "| haptic force range | %.2f – %.2f kgf | 0.2 – 0.8 kgf (Fig. 4.34) |\n"
                 "| mean end-effector speed | %.3f m/s | ≈ 0.27 m/s (Fig. 4.35) |\n"
                 "| minimum clearance to D_min | %.1f mm | (no collision reported) |\n"
                 "| intrusions into D_min | %llu ticks | — |\n| overruns | %llu | — |\n\n"
                 "Pass: no intrusion into any D_min and no overrun. Result: **%s**.\n\n"
                 "Plots: haptic_force.png (Fig. 4.34 style), joints_run.png.\n",
                 static_cast<std::size_t>(scene::kThesisCloudPoints),
                 static_cast<double>(teleop_end - teleop) * 1e-9, sum.haptic_force_min_n / kKgf,
                 sum.haptic_force_max_n / kKgf, sum.mean_ee_speed_mps, sum.min_clearance_m * 1e3,
                 static_cast<unsigned long long>(sum.intrusions), static_cast<unsigned long long>(sum.overruns),
                 sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
