// ibeam-blast: the main job. The simulated operator homes the Falcon, arms the controller, blasts the
// I-beam web of the bridge scene in Teleop, presses the e-stop mid-pass, resets, and the controller
// then blasts a planned raster in PathFollow. Everything runs through the real drivers and the mocks
// in lockstep (1 kHz simulated time).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <utility>

#include "scenario_common.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/hil/wire_reaction.hpp"
#include "vf2/config/robot_link_config.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/core/path.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {
namespace {

using hal::Nanoseconds;
constexpr Nanoseconds kMs = hal::kNsPerMs;
constexpr Nanoseconds kS = hal::kNsPerSec;

struct Timeline {
  Nanoseconds homing_end = 600 * kMs;      // grip pulled out past the index marks and back
  Nanoseconds arm = 800 * kMs;             // reset: clears the stop latched at power-up
  Nanoseconds enable = 1000 * kMs;         // dead-man grip button held from here
  Nanoseconds teleop = 1200 * kMs;         // request Teleop
  Nanoseconds estop_press = 0;             // set from the teleop length
  Nanoseconds estop_hold = 500 * kMs;
  Nanoseconds rearm = 0;                   // reset after the release
  Nanoseconds path = 0;                    // request PathFollow
  Nanoseconds limit = 0;                   // hard end of the run
};

}  // namespace

ScenarioSummary run_ibeam_blast(const ScenarioOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "ibeam-blast";

  // The bridge scene (the thesis's 92,841-point density) and the controller.
  const scene::BridgeLayout layout{};
  // Negative control (issue 16) "stop-too-long": the controller is given a category-1 stop that never
  // sees the arm at rest and lasts 1.5 s, while the wire bounds below stay those of the specification
  // (default_app_params: 1 s) — "drive enable off … allowed (0, 1002] ms" must fail
  // (tests/boards_sim/test_negative_controls.cpp).
  const runtime::AppParams spec = default_app_params();
  runtime::AppParams given = spec;
  if (negative_control(opt, sum) == "stop-too-long") {
    given.at_rest_speed = 0.0;
    given.supervisor.stop_timeout_s = 1.5;
  }
  SimWorld world(opt, scene::default_bridge_cloud(scene::kThesisCloudPoints, opt.seed), given);
  const runtime::AppParams& params = spec;  // what the run is judged by

  Timeline tl;
  const Nanoseconds teleop_len = (opt.quick ? 5 : 20) * kS;
  // The orientation phase opens Teleop (#17, (4.8)–(4.10)): 0.5 s at rest, grip button 2 held while the
  // grip goes 4 mm sideways to the stream and back (1 s each way), released; then the raster.
  const Nanoseconds orient_start = tl.teleop + 500 * kMs, orient_len = 2000 * kMs;
  const Nanoseconds orient_end = orient_start + orient_len, raster_start = orient_end + 300 * kMs;
  tl.estop_press = raster_start + teleop_len;
  tl.rearm = tl.estop_press + tl.estop_hold + 1000 * kMs;
  tl.path = tl.rearm + 500 * kMs;

  // The operator blasts the web face: an I-beam raster of 600 × 300 mm (Fig. 3.27) on x = web.
  haptic::OperatorModelParams op;
  op.seed = opt.seed;
  op.path.kind = haptic::TaskPathKind::IBeamRaster;
  op.path.centre_m = Vec3(layout.beam_web_x, layout.raster_center.y() - 0.3, layout.raster_center.z() + 0.15);
  op.path.axis_u = Vec3::UnitY();
  op.path.axis_v = -Vec3::UnitZ();
  op.path.raster_width_m = 0.6;
  op.path.raster_height_m = 0.3;
  op.path.raster_pitch_m = 0.05;
  op.speed_factor = 0.5;
  haptic::OperatorModel operator_model(op);

  // The PathFollow pass: a planned raster on the same face, nozzle normal to the web.
  std::array<Waypoint, 64> raster{};
  const double height = opt.quick ? 0.1 : 0.3;
  const std::size_t n = make_raster(op.path.centre_m, Vec3::UnitY(), -Vec3::UnitZ(), 0.6, height,
                                    opt.quick ? 0.1 : 0.05, Vec3::UnitX(), params.path_stream_length, raster.data(),
                                    raster.size());
  if (world.app->load_path(raster.data(), n) != Status::Ok) sum.failures.push_back("the planned raster was refused");
  tl.limit = tl.path + static_cast<Nanoseconds>((world.app->path().length() / params.path_speed + 3.0) * 1e9);

  bool enable = false;
  bool teleop_done = false;
  Nanoseconds path_finished_at = 0;
  Nanoseconds estop_pressed_at = -1;
  bool measuring_press = false;
  Pose orient_pose{};
  Vec3 orient_side = Vec3::Zero();
  double orient_turn = std::numeric_limits<double>::quiet_NaN(), orient_drift = orient_turn;
  bool orient_seen = false;

  world.script = [&](Nanoseconds now) {
    mocks::MockFalcon& falcon = world.board->falcon_mock();
    // Homing: pull the grip out toward the user past the index marks, then back to the centre.
    if (now < tl.homing_end) {
      const double f = static_cast<double>(now) / static_cast<double>(tl.homing_end);
      const double z = 0.04 * std::sin(kPi * f);
      falcon.set_grip_position(Vec3(0.0, 0.0, z));
    }
    if (now == tl.arm) world.app->request(runtime::Request::Reset);
    if (now == tl.enable) enable = true;
    if (now == tl.teleop) world.app->request(runtime::Request::Teleop);
    // The orientation phase: the spot locked, the nozzle tilted and back, measured on the mock robot.
    if (now == orient_start) {
      orient_pose = measured_end_effector(world);
      Vec3 side = orient_pose.R.col(2).cross(Vec3::UnitZ());
      if (side.norm() < 0.3) side = orient_pose.R.col(2).cross(Vec3::UnitY());
      orient_side = world.app->haptic_loop().mapper().rotation().transpose() * side.normalized();
      orient_turn = orient_drift = 0.0;
    }
    if (now >= orient_start && now < orient_end) {
      const double f = static_cast<double>(now - orient_start) / static_cast<double>(orient_len);
      falcon.set_grip_position(orient_side * (0.004 * (f < 0.5 ? 2.0 * f : 2.0 - 2.0 * f)));
      const Pose e = measured_end_effector(world);
      orient_turn = std::fmax(orient_turn, std::atan2(orient_pose.R.col(2).cross(e.R.col(2)).norm(),
                                                      orient_pose.R.col(2).dot(e.R.col(2))) * 180.0 / kPi);
      orient_drift = std::fmax(orient_drift, (e.p - orient_pose.p).norm() * 1e3);
      if (world.app->teleop().mode() == runtime::TeleopMode::Orientation) orient_seen = true;
    }
    // Teleop: the operator model follows the raster through the workspace mapping it sees.
    if (now >= raster_start && now < tl.estop_press && world.app->state() == SafetyState::Teleop) {
      (void)world.operator_step(operator_model);
    }
    if (now == tl.estop_press) {
      world.board->safety_node().press_estop();
      estop_pressed_at = now;
      measuring_press = true;
      teleop_done = true;
    }
    if (measuring_press && !world.app->gates().blast_valve && !world.app->gates().motion_from_operator &&
        world.app->state() != SafetyState::Teleop) {
      sum.estop_press_to_gate_ticks =
          std::max<std::uint64_t>(sum.estop_press_to_gate_ticks, static_cast<std::uint64_t>((now - estop_pressed_at) / kMs));
      measuring_press = false;
    }
    if (now == tl.estop_press + tl.estop_hold) world.board->safety_node().release_estop();
    // Before the reset, read the wires: the stop is complete (Stopping lasts ≤ stop_timeout_s < the
    // hold + 1 s), and every edge since the press is still in the mocks' logs.
    if (now == tl.rearm) sum.estop_wire = measure_wire_reaction(*world.board, estop_press_frame(*world.board, tl.estop_press));
    if (now == tl.rearm) world.app->request(runtime::Request::Reset);
    if (now == tl.path) world.app->request(runtime::Request::Path);
    if (world.app->state() == SafetyState::PathFollow && world.app->path().current().finished && path_finished_at == 0)
      path_finished_at = now;
    if (path_finished_at != 0 && now > path_finished_at + 300 * kMs) enable = false;  // let go: Hold
    const bool orient_held = now >= orient_start && now < orient_end;
    falcon.set_buttons(static_cast<std::uint8_t>((enable ? 0x1 : 0x0) | (enable && orient_held ? 0x2 : 0x0)));
  };

  world.run(tl.limit, [&](Nanoseconds now) {
    return path_finished_at != 0 && now > path_finished_at + 600 * kMs;
  });

  world.finish(sum);
  sum.path_length_m = world.app->path().length();
  sum.path_completed_m = world.app->path().current().arc_length;

  // Pass criteria of the main job.
  if (!teleop_done) sum.failures.push_back("teleop phase did not run to the e-stop");
  sum.figures.emplace_back("orientation_turn_deg", orient_turn);
  sum.figures.emplace_back("orientation_spot_drift_mm", orient_drift);
  if (!orient_seen) sum.failures.push_back("the orientation phase did not reach orientation mode");
  if (!(orient_turn >= 10.0)) {
    char m[120];
    std::snprintf(m, sizeof m, "the orientation phase turned the nozzle %.1f deg, at least 10 needed", orient_turn);
    sum.failures.push_back(m);
  }
  if (sum.estop_presses < 1) sum.failures.push_back("the e-stop press was not seen by the controller");
  if (sum.estop_reaction_ticks > 1) sum.failures.push_back("outputs not gated within one tick of the e-stop input");
  // On the wires (mock clock, from the press frame on the bus). Bounds from the configuration: the
  // RPDO on change reaches the node at its next read (1 tick) — 2 ticks allowed; the zero-force packet
  // the same over USB; drive enable and the `$H` only once the category-1 stop has ended (≤ the
  // supervisor's stop timeout), the `$H` then behind at most one closed-loop exchange on the line.
  {
    const WireReaction& w = sum.estop_wire;
    const double tick_ms = params.dt * 1e3;
    const double stop_ms = params.supervisor.stop_timeout_s * 1e3;
    const config::RobotLinkConfig& link = world.board->params().robot_link;
    const double line_ms = (link.period_s + config::wire_time_s(config::kClosedLoopExchangeBytes, link.baud) +
                            config::wire_time_s(12, link.baud)) * 1e3;
    const struct { const char* what; const WireFigure* f; double bound_ms; } checks[] = {
        {"blast valve off (RPDO on the bus)", &w.blast_valve_off, 2 * tick_ms},
        {"zero force (Falcon packet)", &w.zero_force, 2 * tick_ms},
        {"drive enable off (RPDO on the bus)", &w.drive_enable_off, stop_ms + 2 * tick_ms},
        {"robot hold ($H on the serial wire)", &w.robot_hold, stop_ms + line_ms + 2 * tick_ms},
    };
    if (w.reference < 0) sum.failures.push_back("the e-stop press frame was not seen on the CAN bus");
    else
      for (const auto& c : checks) {
        char m[160];
        if (!c.f->measured())
          std::snprintf(m, sizeof m, "e-stop: %s %s", c.what, to_string(c.f->status));
        else if (!(c.f->ms() > 0.0) || c.f->ms() > c.bound_ms)
          std::snprintf(m, sizeof m, "e-stop: %s %.3f ms after the press frame, allowed (0, %.3f] ms", c.what, c.f->ms(), c.bound_ms);
        else
          continue;
        sum.failures.push_back(m);
      }
  }
  if (path_finished_at == 0) sum.failures.push_back("the PathFollow pass did not finish");
  if (sum.final_state != "Hold") sum.failures.push_back("expected to end in Hold, ended in " + sum.final_state);
  return finish_scenario(std::move(sum), wall_start);
}

}  // namespace vf2::hil
