// orientation-mode and stream-length: Teleop's 3-DOF modes (#17, boards/README.md) driven by a scripted
// operator through the real Falcon driver and the mock Falcon, measured on the robot the mock DENSO
// controller moved (measured_end_effector: its joints, the controller's J7).
//
// orientation-mode (thesis §4.2.1, Fig. 4.6, (4.8)–(4.10)): in Teleop at rest, button 2 pressed, the grip
// moved 9 mm sideways to the stream (225 mm of cursor at k_sc = 25) in 4 s, held 1.5 s, released.
//   Pass: the nozzle direction turns ≥ 30° while the spot stays within 5 mm of where it was at the press
//   (spot_drift_max_mm), no target step > 5 mm and no spring-force step > 0.5 N at the press or the
//   release (jump_max_mm, force_step_max_n), Teleop throughout, no intrusion.
// stream-length: the same bring-up with J7 at 200 mm; button 3 pressed, the grip moved 8 mm back along
//   the stream (200 mm of cursor) in 4 s, held 1 s, released; then the grip 4 mm across and 3 mm back along
//   the stream in position mode. Pass: the operator's stream length 200 → 400 mm (± 10), J7 there at the
//   release and at the end (± 10 mm: position mode holds J7), the spot within 5 mm of its place at the
//   press, the length unchanged (< 0.5 mm) after the release.
// Negative controls (tests/boards_sim/test_teleop_scenarios.cpp): the same grip motion with the button
// never pressed fails them; orientation-mode with the held slope set to k_s_per_m's 200 /m fails its drift;
// stream-length with J7 free in position mode (the thesis's (3.30)) fails the hold.
//
// Both run the shipped configuration (default_app_params, which a test keeps equal to config/sim.toml's and
// bridge_pc.toml's attraction). The held spot's attraction has its own slope vf2.k_s_held_per_m = 2000 /m:
// (3.28) is flat (< 1 % of K_att) below ln(1/(99 ε0))/K_s — 23 mm at k_s_per_m's 200 /m, 2.3 mm at
// 2000 /m — and the locked spot drifts within that (24 mm measured at 200 /m in session 5).
// Quick and full are the same run (≈ 8 s simulated).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>

#include "scenario_common.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/hil/teleop_scenarios.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {
namespace {

using hal::Nanoseconds;
constexpr Nanoseconds kMs = hal::kNsPerMs;
constexpr std::uint8_t kEnable = 0x1, kOrientationButton = 0x2, kStreamButton = 0x4;
constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

double angle_deg(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / kPi; }

// The scripted operator: homing, reset, dead-man, Teleop; then a button held over a straight grip
// motion (device frame) from `press` on, released at `release`; the grip afterwards moved by `after`.
struct Operator {
  Nanoseconds press = 1600 * kMs;
  Nanoseconds move_start = 1700 * kMs;
  Nanoseconds move_ms = 4000;
  Nanoseconds release = 0;
  Nanoseconds after_ms = 0;
  Nanoseconds end = 0;
  std::uint8_t button = 0;   // 0 = the negative control: none pressed
  Vec3 grip = Vec3::Zero();  // device frame
  Vec3 delta = Vec3::Zero(); // the motion while held, device frame (set at the press)
  Vec3 after = Vec3::Zero(); // the motion after the release, device frame
  Vec3 from = Vec3::Zero();
  bool seen_teleop = false;
  bool left_teleop = false;

  void tick(SimWorld& w, Nanoseconds now) {
    mocks::MockFalcon& f = w.board->falcon_mock();
    if (now < 400 * kMs) f.set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * static_cast<double>(now) / 400e6)));
    if (now == 450 * kMs) w.app->request(runtime::Request::Reset);
    if (now == 550 * kMs) w.app->request(runtime::Request::Teleop);
    if (now > 600 * kMs && now < end) {
      if (w.app->state() == SafetyState::Teleop) seen_teleop = true;
      else if (seen_teleop) left_teleop = true;
    }
    Vec3 g = grip;
    if (now >= move_start && now < move_start + move_ms * kMs)
      g = from + delta * (static_cast<double>(now - move_start) / static_cast<double>(move_ms * kMs));
    else if (now >= move_start + move_ms * kMs && now < release + 200 * kMs)
      g = from + delta;
    else if (now >= release + 200 * kMs)
      g = from + delta + after * std::fmin(1.0, static_cast<double>(now - release - 200 * kMs) / static_cast<double>(after_ms * kMs));
    if (now >= 400 * kMs) (void)f.set_grip_position(g);
    std::uint8_t b = now >= 500 * kMs ? kEnable : 0;
    if (now >= press && now < release) b |= button;
    f.set_buttons(b);
  }
};

// Steps at the mode switches: the spot target's step and the spring force's (before the limiter).
struct SwitchSteps {
  runtime::TeleopMode mode = runtime::TeleopMode::Position;
  Vec3 point = Vec3::Zero(), spring = Vec3::Zero();
  bool started = false;
  int switches = 0;
  double jump_max = 0.0, force_max = 0.0;
  void tick(const runtime::ControlApp& app) {
    if (app.state() != SafetyState::Teleop) {
      started = false;
      return;
    }
    const runtime::TeleopMode m = app.teleop().mode();
    const Vec3 p = app.last_targets().point;
    const Vec3 s = app.haptic_output().spring_force_device;
    if (started && m != mode) {
      ++switches;
      jump_max = std::fmax(jump_max, (p - point).norm());
      force_max = std::fmax(force_max, (s - spring).norm());
    }
    started = true;
    mode = m;
    point = p;
    spring = s;
  }
};

// The shipped parameters (default_app_params = config/sim.toml's attraction, a test checks), with the
// variant's held slope for the negative control.
runtime::AppParams teleop_params(const TeleopModeVariant& v, double q7) {
  runtime::AppParams p = default_app_params();
  if (v.k_s_held > 0.0) p.controller.vf2.attractive.k_s_held = v.k_s_held;
  if (v.axis_point_weight > 0.0) p.controller.vf2.attractive.axis_point_weight = v.axis_point_weight;
  p.hold_stream_length = v.hold_stream_length;
  p.controller.q_initial[6] = q7;
  return p;
}
double held_slope(const SimWorld& w) { return w.app->controller().config().vf2.attractive.k_s_held; }

// A device-frame unit vector that moves the cursor perpendicular to the stream direction n (world).
Vec3 sideways_device(const SimWorld& w, const Vec3& n) {
  Vec3 side = n.cross(Vec3::UnitZ());
  if (side.norm() < 0.3) side = n.cross(Vec3::UnitY());
  return w.app->haptic_loop().mapper().rotation().transpose() * side.normalized();
}

void add_figure(ScenarioSummary& s, const char* key, double value) { s.figures.emplace_back(key, value); }

// DIR/teleop.csv: the robot as the mock controller moved it, every 5 ms (plot_run.py draws teleop_modes.png
// from it, Fig. 3.28 style: the spot's path with the nozzle drawn along it, the turn and the drift over time).
class TeleopTrace {
 public:
  explicit TeleopTrace(const ScenarioOptions& opt) {
    std::error_code ec;
    std::filesystem::create_directories(opt.out_dir, ec);
    path_ = (std::filesystem::path(opt.out_dir) / "teleop.csv").string();
    f_ = std::fopen(path_.c_str(), "w");
    if (f_ != nullptr)
      std::fprintf(f_, "time_ns,phase,teleop_mode,spot_x_m,spot_y_m,spot_z_m,nozzle_x,nozzle_y,nozzle_z,q7_m,stream_length_m,"
                       "target_x_m,target_y_m,target_z_m\n");
  }
  ~TeleopTrace() {
    if (f_ != nullptr) std::fclose(f_);
  }
  TeleopTrace(const TeleopTrace&) = delete;
  TeleopTrace& operator=(const TeleopTrace&) = delete;
  // `phase`: 0 before the operator's action (button press, stylus tilt), 1 during it, 2 after.
  void tick(const SimWorld& w, Nanoseconds now, int phase) {
    if (f_ == nullptr || now % (5 * kMs) != 0) return;
    const bool teleop = w.app->state() == SafetyState::Teleop;
    const Pose e = measured_end_effector(w);
    const Vec3 n = e.R.col(2);
    const Vec3 t = w.app->last_targets().point;
    std::fprintf(f_, "%lld,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<long long>(now), phase,
                 teleop ? runtime::telemetry_code(w.app->teleop().mode()) : 0, e.p.x(), e.p.y(), e.p.z(), n.x(), n.y(),
                 n.z(), w.app->controller().robot().state().q[6], teleop ? w.app->teleop().stream_length() : kNotMeasured,
                 t.x(), t.y(), t.z());
  }
  // Closes the file; false when it could not be written (a failure of the scenario: its plot would be missing).
  [[nodiscard]] bool close() {
    if (f_ == nullptr) return false;
    const bool written = std::ferror(f_) == 0;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    return written && closed;
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

}  // namespace

ScenarioSummary run_orientation_mode_variant(const ScenarioOptions& opt, const TeleopModeVariant& v) {
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "orientation-mode";
  SimWorld world(opt, scene::default_bridge_cloud(20'000, opt.seed), teleop_params(v, 0.25));

  Operator op;
  op.button = v.press_button ? kOrientationButton : 0;
  op.release = op.move_start + op.move_ms * kMs + 1500 * kMs;
  op.after_ms = 1;
  op.end = op.release + 1000 * kMs;
  Pose at_press{};
  bool pressed = false;
  double drift_max = kNotMeasured, turn_max = kNotMeasured;
  SwitchSteps steps;
  TeleopTrace trace(opt);

  world.script = [&](Nanoseconds now) {
    steps.tick(*world.app);
    trace.tick(world, now, now < op.press ? 0 : now < op.release ? 1 : 2);
    if (now == op.press) {
      at_press = measured_end_effector(world);
      op.from = op.grip;
      op.delta = sideways_device(world, at_press.R.col(2)) * 0.009;
      pressed = world.app->state() == SafetyState::Teleop;
      drift_max = turn_max = 0.0;
    }
    if (pressed && now > op.press && now <= op.release) {
      const Pose e = measured_end_effector(world);
      drift_max = std::fmax(drift_max, (e.p - at_press.p).norm() * 1e3);
      turn_max = std::fmax(turn_max, angle_deg(at_press.R.col(2), e.R.col(2)));
    }
    op.tick(world, now);
  };
  world.run(op.end, nullptr);
  world.finish(sum);

  const double jump_mm = steps.switches >= 2 ? steps.jump_max * 1e3 : kNotMeasured;
  const double force_step = steps.switches >= 2 ? steps.force_max : kNotMeasured;
  add_figure(sum, "spot_drift_max_mm", drift_max);
  add_figure(sum, "nozzle_turn_deg", turn_max);
  add_figure(sum, "jump_max_mm", jump_mm);
  add_figure(sum, "force_step_max_n", force_step);
  add_figure(sum, "k_s_held_per_m", held_slope(world));

  char m[200];
  if (!pressed) sum.failures.push_back("Teleop was not reached before the press");
  if (op.left_teleop) sum.failures.push_back("Teleop was left during the run (" + sum.final_state + ")");
  if (!(turn_max >= 30.0)) {
    std::snprintf(m, sizeof m, "the nozzle direction turned %.1f deg, at least 30 needed", turn_max);
    sum.failures.push_back(m);
  }
  if (!(drift_max <= 5.0)) {
    std::snprintf(m, sizeof m, "the spot drifted %.1f mm from its lock, at most 5 allowed", drift_max);
    sum.failures.push_back(m);
  }
  if (steps.switches < 2) {
    sum.failures.push_back("press and release not both seen as mode switches (" + std::to_string(steps.switches) + ")");
  } else {
    if (!(jump_mm <= 5.0)) {
      std::snprintf(m, sizeof m, "the spot target stepped %.1f mm at a switch, at most 5 allowed", jump_mm);
      sum.failures.push_back(m);
    }
    if (!(force_step <= 0.5)) {
      std::snprintf(m, sizeof m, "the spring force stepped %.2f N at a switch, at most 0.5 allowed", force_step);
      sum.failures.push_back(m);
    }
  }

  if (!trace.close()) sum.failures.push_back(trace.path() + " could not be written");
  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# orientation-mode — the nozzle tilted about the locked spot (thesis §4.2.1, Fig. 4.6)\n\n"
                 "Teleop on the bridge scene through the real drivers and the mocks; button 2 %s at %.1f s, the grip "
                 "9 mm sideways to the stream in 4 s, released at %.1f s. Measured on the mock robot's joints.\n\n"
                 "| figure | value | pass |\n|---|---|---|\n"
                 "| nozzle turn | %.1f° | ≥ 30° |\n| spot drift from its lock | %.1f mm | ≤ 5 mm |\n"
                 "| spot target step at press/release | %.2f mm | ≤ 5 mm |\n| spring force step at press/release | %.3f N | ≤ 0.5 N |\n\n"
                 "The held spot's slope of (3.28), vf2.k_s_held_per_m: %.0f /m (the shipped configuration; "
                 "k_s_per_m's 200 /m leaves a 23 mm dead zone, the negative control).\n\n"
                 "Plots: teleop_modes.png (Fig. 3.28 style: the spot's path with the nozzle drawn along it, the nozzle turn and the spot's drift over time, the mode shaded), ee_trajectory.png, haptic_force.png. Data: teleop.csv (measured, every 5 ms), telemetry.csv.\n\nResult: **%s**.\n",
                 v.press_button ? "pressed" : "NOT pressed (negative control)", static_cast<double>(op.press) * 1e-9,
                 static_cast<double>(op.release) * 1e-9, turn_max, drift_max, jump_mm, force_step, held_slope(world),
                 sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

ScenarioSummary run_stream_length_variant(const ScenarioOptions& opt, const TeleopModeVariant& v) {
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "stream-length";
  SimWorld world(opt, scene::default_bridge_cloud(20'000, opt.seed), teleop_params(v, 0.20));

  Operator op;
  op.button = v.press_button ? kStreamButton : 0;
  op.release = op.move_start + op.move_ms * kMs + 1000 * kMs;
  op.after_ms = 1000;
  op.end = op.release + 1700 * kMs;
  Pose at_press{};
  bool pressed = false;
  double drift_max = kNotMeasured, l_start = kNotMeasured, l_set = kNotMeasured, q7_set = kNotMeasured;
  TeleopTrace trace(opt);

  world.script = [&](Nanoseconds now) {
    trace.tick(world, now, now < op.press ? 0 : now < op.release ? 1 : 2);
    if (now == op.press) {
      at_press = measured_end_effector(world);
      const Vec3 back = -(world.app->haptic_loop().mapper().rotation().transpose() * at_press.R.col(2));
      op.from = op.grip;
      op.delta = back * 0.008;
      // After the release the grip moves across the stream and back along it in position mode: J7 must
      // hold the set length (the thesis's (3.30) would move it with the spot, the negative control).
      op.after = sideways_device(world, at_press.R.col(2)) * 0.004 + back * 0.003;
      pressed = world.app->state() == SafetyState::Teleop;
      l_start = world.app->teleop().stream_length() * 1e3;
      drift_max = 0.0;
    }
    if (pressed && now > op.press && now <= op.release)
      drift_max = std::fmax(drift_max, (measured_end_effector(world).p - at_press.p).norm() * 1e3);
    if (now == op.release) {
      l_set = world.app->teleop().stream_length() * 1e3;
      q7_set = world.app->controller().robot().state().q[6] * 1e3;
    }
    op.tick(world, now);
  };
  world.run(op.end, nullptr);
  world.finish(sum);
  const double l_end = world.app->teleop().stream_length() * 1e3;
  const double q7_end = world.app->controller().robot().state().q[6] * 1e3;
  add_figure(sum, "stream_length_start_mm", l_start);
  add_figure(sum, "stream_length_set_mm", l_set);
  add_figure(sum, "stream_length_end_mm", l_end);
  add_figure(sum, "j7_at_release_mm", q7_set);
  add_figure(sum, "j7_end_mm", q7_end);  // position mode holds J7 at the set length
  add_figure(sum, "spot_drift_max_mm", drift_max);
  add_figure(sum, "k_s_held_per_m", held_slope(world));

  char m[200];
  if (!pressed) sum.failures.push_back("Teleop was not reached before the press");
  if (op.left_teleop) sum.failures.push_back("Teleop was left during the run (" + sum.final_state + ")");
  if (!(std::fabs(l_start - 200.0) <= 5.0)) {
    std::snprintf(m, sizeof m, "the stream length at the press was %.1f mm, 200 expected", l_start);
    sum.failures.push_back(m);
  }
  if (!(std::fabs(l_set - 400.0) <= 10.0)) {
    std::snprintf(m, sizeof m, "the operator set the stream length to %.1f mm, 400 +/- 10 expected", l_set);
    sum.failures.push_back(m);
  }
  if (!(std::fabs(l_end - l_set) < 0.5)) {
    std::snprintf(m, sizeof m, "the stream length did not hold after the release: %.1f -> %.1f mm", l_set, l_end);
    sum.failures.push_back(m);
  }
  if (!(std::fabs(q7_set - l_set) <= 10.0)) {
    std::snprintf(m, sizeof m, "J7 was at %.1f mm at the release, the set %.1f mm +/- 10 expected", q7_set, l_set);
    sum.failures.push_back(m);
  }
  if (!(std::fabs(q7_end - l_set) <= 10.0)) {
    std::snprintf(m, sizeof m, "J7 was not held in position mode: %.1f mm at the end, the set %.1f mm +/- 10 expected",
                  q7_end, l_set);
    sum.failures.push_back(m);
  }
  if (!(drift_max <= 5.0)) {
    std::snprintf(m, sizeof m, "the spot drifted %.1f mm while the length changed, at most 5 allowed", drift_max);
    sum.failures.push_back(m);
  }

  if (!trace.close()) sum.failures.push_back(trace.path() + " could not be written");
  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# stream-length — J7 set by the operator in Teleop\n\n"
                 "Button 3 %s at %.1f s, the grip 8 mm back along the stream in 4 s, released at %.1f s, then the grip "
                 "4 mm across and 3 mm back along the stream in position mode. Through the real drivers and the mocks.\n\n"
                 "| figure | value | pass |\n|---|---|---|\n"
                 "| stream length at the press | %.1f mm | 200 ± 5 |\n| set by the operator | %.1f mm | 400 ± 10 |\n"
                 "| at the end (held) | %.1f mm | = set ± 0.5 |\n| J7 at the release | %.1f mm | = set ± 10 |\n"
                 "| J7 at the end (position mode, %s) | %.1f mm | = set ± 10 |\n"
                 "| spot drift while setting | %.1f mm | ≤ 5 |\n\nk_s_held_per_m %.0f /m.\n\n"
                 "Plots: teleop_modes.png (Fig. 3.28 style: the spot's path with the nozzle drawn along it, the nozzle turn and the spot's drift over time, the mode shaded), ee_trajectory.png, haptic_force.png. Data: teleop.csv (measured, every 5 ms), telemetry.csv.\n\nResult: **%s**.\n",
                 v.press_button ? "held" : "NOT held (negative control)", static_cast<double>(op.press) * 1e-9,
                 static_cast<double>(op.release) * 1e-9, l_start, l_set, l_end, q7_set,
                 v.hold_stream_length ? "J7 held" : "J7 free: negative control", q7_end, drift_max, held_slope(world),
                 sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

ScenarioSummary run_six_dof_variant(const ScenarioOptions& opt, const TeleopModeVariant& v) {
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "six-dof";
  runtime::AppParams params = teleop_params(v, 0.25);
  params.haptic.device = v.use_pose ? haptic::DeviceKind::SixDofForce3 : haptic::DeviceKind::ThreeDof;
  SimBoardParams board = default_sim_params(sim_firmware_dir(), opt.seed);
  board.six_dof_stylus = true;
  SimWorld world(opt, scene::default_bridge_cloud(20'000, opt.seed), params, &board);

  // The operator holds the stylus along the nozzle from the start (its pose as the robot's end-effector
  // link, in the device frame), so Teleop starts without an orientation error.
  const Mat3 R_c = world.app->haptic_loop().mapper().rotation();
  const Mat3 R_e = world.app->controller().frames()[params.controller.model.end_effector_frame].R;
  const Eigen::Quaterniond start(Mat3(R_c.transpose() * R_e));
  mocks::MockStylus& stylus = world.board->stylus_mock();
  stylus.set_pose(Vec3::Zero(), start);

  const Nanoseconds tilt = 1600 * kMs, tilt_ms = 4000, end = tilt + tilt_ms * kMs + 1500 * kMs;
  constexpr double kTiltDeg = 35.0;
  Vec3 axis_dev = Vec3::UnitX();
  Pose at_tilt{};
  bool reached = false, left = false;
  double drift_max = kNotMeasured, turn_max = kNotMeasured, stylus_turn = kNotMeasured;
  // Why the spot lags (item 3 of #17): how far the spot's own target (the stylus tip through the workspace
  // mapping) moved during the turn, and whether the axis target of (4.17) sits where the controller's (3.33)
  // puts it: ‖p_a1 − p_a2‖ = 97 mm + the held l_s, and the robot's ‖p_e1 − p_e2‖ = 97 mm + q7.
  double target_drift_max = kNotMeasured, axis_mismatch_max = kNotMeasured, link_mismatch_max = kNotMeasured;
  Vec3 target_at_tilt = Vec3::Zero();
  TeleopTrace trace(opt);
  world.script = [&](Nanoseconds now) {
    trace.tick(world, now, now < tilt ? 0 : now < tilt + tilt_ms * kMs ? 1 : 2);
    if (world.app->state() == SafetyState::Teleop && world.app->teleop().mode() == runtime::TeleopMode::SixDof) {
      const auto& h = world.app->haptic_output();
      const double want = world.app->teleop().exit_to_spot();
      const FrameSet& fk = world.app->controller().frames();
      const int ee = params.controller.model.end_effector_frame;
      const double link = (fk[ee].p - fk[ee - 1].p).norm() - (world.app->teleop().params().stream_offset +
                                                              world.app->controller().robot().state().q[6]);
      axis_mismatch_max = std::fmax(std::isnan(axis_mismatch_max) ? 0.0 : axis_mismatch_max,
                                    std::fabs((h.targets[0] - h.targets[1]).norm() - want) * 1e3);
      link_mismatch_max = std::fmax(std::isnan(link_mismatch_max) ? 0.0 : link_mismatch_max, std::fabs(link) * 1e3);
    }
    if (now == tilt) target_at_tilt = world.app->last_targets().point;
    if (now >= tilt)
      target_drift_max = std::fmax(std::isnan(target_drift_max) ? 0.0 : target_drift_max,
                                   (world.app->last_targets().point - target_at_tilt).norm() * 1e3);
    if (now == 450 * kMs) world.app->request(runtime::Request::Reset);
    if (now == 550 * kMs) world.app->request(runtime::Request::Teleop);
    if (now > 600 * kMs && now < end) {
      if (world.app->state() == SafetyState::Teleop) reached = true;
      else if (reached) left = true;
    }
    if (now == tilt) {
      at_tilt = measured_end_effector(world);
      // Tilt about the tip, about an axis perpendicular to the stream (device frame).
      axis_dev = R_c.transpose() * at_tilt.R.col(2).cross(R_c * sideways_device(world, at_tilt.R.col(2)));
      axis_dev.normalize();
      drift_max = turn_max = 0.0;
    }
    if (now >= tilt) {
      const double f = std::fmin(1.0, static_cast<double>(now - tilt) / static_cast<double>(tilt_ms * kMs));
      const Eigen::AngleAxisd turn(f * kTiltDeg * kPi / 180.0, axis_dev);
      stylus.set_pose(Vec3::Zero(), Eigen::Quaterniond(turn) * start);
      stylus_turn = f * kTiltDeg;
      const Pose e = measured_end_effector(world);
      drift_max = std::fmax(drift_max, (e.p - at_tilt.p).norm() * 1e3);
      turn_max = std::fmax(turn_max, angle_deg(at_tilt.R.col(2), e.R.col(2)));
    }
    stylus.set_buttons(now >= 500 * kMs ? kEnable : 0);
  };
  world.run(end, nullptr);
  world.finish(sum);
  add_figure(sum, "stylus_turn_deg", stylus_turn);
  add_figure(sum, "nozzle_turn_deg", turn_max);
  const double final_drift = (measured_end_effector(world).p - at_tilt.p).norm() * 1e3;
  add_figure(sum, "spot_drift_max_mm", drift_max);
  add_figure(sum, "spot_final_drift_mm", final_drift);
  add_figure(sum, "spot_target_drift_max_mm", target_drift_max);
  add_figure(sum, "axis_target_mismatch_max_mm", axis_mismatch_max);
  add_figure(sum, "axis_link_mismatch_max_mm", link_mismatch_max);
  add_figure(sum, "k_s_held_per_m", held_slope(world));
  add_figure(sum, "axis_point_weight", world.app->controller().config().vf2.attractive.axis_point_weight);

  char m[200];
  if (!reached) sum.failures.push_back("Teleop was not reached with the stylus");
  // (4.17)'s l_s and the controller's (3.33) must name the same point: the haptic loop is given 97 mm + the
  // held stream length (TeleopTargets::exit_to_spot), the controller adds the 97 mm to Targets::stream_length.
  if (!(axis_mismatch_max <= 0.1)) {
    std::snprintf(m, sizeof m, "the haptic loop's axis point is %.2f mm off the controller's (4.17) vs (3.33)", axis_mismatch_max);
    sum.failures.push_back(m);
  }
  if (left) sum.failures.push_back("Teleop was left during the run (" + sum.final_state + ")");
  if (!(turn_max >= 30.0)) {
    std::snprintf(m, sizeof m, "the nozzle turned %.1f deg with the stylus's %.0f, at least 30 needed", turn_max, kTiltDeg);
    sum.failures.push_back(m);
  }
  // The spot during the turn and 1.5 s after it. The two axis points that turn the nozzle pull with
  // axis_point_weight·K_att each against the spot's K_att: at the thesis's weight 1 the spot lagged 69.7 mm
  // mid-turn (160 mm in session 5 with every slope at 2000 /m); at the shipped 0.5, 7.7 mm (and the spot at the
  // held slope: 2.1 mm after the turn instead of 19.9 mm in (3.28)'s 23 mm dead zone).
  if (!(drift_max <= 20.0)) {
    std::snprintf(m, sizeof m, "the spot lagged %.1f mm from its place during the turn, at most 20 allowed", drift_max);
    sum.failures.push_back(m);
  }
  if (!(final_drift <= 5.0)) {
    std::snprintf(m, sizeof m, "the spot ended %.1f mm from where it was before the turn, at most 5 allowed", final_drift);
    sum.failures.push_back(m);
  }
  if (!trace.close()) sum.failures.push_back(trace.path() + " could not be written");
  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# six-dof — the stylus pose drives the three points (thesis §4.2.2, Fig. 4.8, (4.17)–(4.19))\n\n"
                 "StylusDevice ↔ MockStylus (hal/mocks/STYLUS_PROTOCOL.md) in place of the Falcon; haptic device kind "
                 "%s. The stylus held along the nozzle, then turned %.0f° about its tip in 4 s from %.1f s. Measured "
                 "on the mock robot's joints.\n\n| figure | value | pass |\n|---|---|---|\n"
                 "| nozzle turn | %.1f° | ≥ 30° |\n| spot drift during the turn | %.1f mm | ≤ 20 mm |\n"
                 "| spot 1.5 s after the turn | %.1f mm | ≤ 5 mm |\n\nk_s_held_per_m %.0f /m, axis_point_weight %.2f.\n\n"
                 "Plots: teleop_modes.png (Fig. 3.28 style: the spot's path with the nozzle drawn along it, the nozzle turn and the spot's drift over time, the mode shaded), ee_trajectory.png, haptic_force.png. Data: teleop.csv (measured, every 5 ms), telemetry.csv.\n\nResult: **%s**.\n",
                 v.use_pose ? "six-dof (pose used)" : "3-DOF (pose dropped: negative control)", kTiltDeg,
                 static_cast<double>(tilt) * 1e-9, turn_max, drift_max, final_drift, held_slope(world),
                 world.app->controller().config().vf2.attractive.axis_point_weight, sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

ScenarioSummary run_orientation_mode(const ScenarioOptions& opt) { return run_orientation_mode_variant(opt, {}); }
ScenarioSummary run_six_dof(const ScenarioOptions& opt) { return run_six_dof_variant(opt, {}); }
ScenarioSummary run_stream_length(const ScenarioOptions& opt) { return run_stream_length_variant(opt, {}); }

}  // namespace vf2::hil
