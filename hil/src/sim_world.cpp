#include "vf2/hil/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "vf2/core/field/geometry.hpp"
#include "vf2/core/supervisor.hpp"
#include "vf2/runtime/view_snapshot.hpp"

namespace vf2::hil {

runtime::AppParams default_app_params() {
  runtime::AppParams p;
  p.controller.q_initial = (JointVec() << 0, 0, 0, 0, 0, 0, 0.25).finished();
  // The field depth of the shipped configurations (config/sim.toml, config/bridge_pc.toml: er_mode =
  // "approach_speed"; a test keeps them equal), not the core's thesis default (3.54), which oscillates in the
  // stiff wall of Fig. 4.15 (fig-4-15-kf runs it as the oscillation invariant's negative control).
  p.controller.vf2.er.mode = field::ErMode::ApproachSpeed;
  // The 6-DOF axis points' weight of the shipped configurations (vf2.axis_point_weight = 0.5, the reader's
  // default; a test keeps them equal), not the core's thesis default 1 (the spot lags 70 mm in six-dof).
  p.controller.vf2.attractive.axis_point_weight = 0.5;
  // The built-in thesis defaults, not read from a file: the Controller, HapticLoop and map
  // constructors check them (they throw), so a sim world that constructs at all runs a valid one.
  p.config_valid = true;
  return p;
}

std::string oscillation_text(const OscillationMonitor& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "sustained oscillation in a field: J%d reversed its speed %u times within %.1f s (each swing above "
                "%.0f °/s; allowed fewer than %u), last at tick %llu",
                m.worst_joint() + 1, m.worst_reversals(), static_cast<double>(m.params().window_ticks) * 1e-3,
                m.params().speed_threshold * 180.0 / 3.14159265358979323846, m.params().reversals,
                static_cast<unsigned long long>(m.worst_tick()));
  return buf;
}

namespace {
FrameSet measured_frames(const SimWorld& w) {
  JointVec q = w.app->controller().robot().state().q;  // J7: the controller's stream length
  const hal::ArmJoints& arm = w.board->denso_mock().q();
  for (std::size_t j = 0; j < hal::kArmJoints; ++j) q[static_cast<int>(j)] = arm[j];
  FrameSet fk{};
  (void)forward_kinematics(w.params.controller.model, q, fk);
  return fk;
}
}  // namespace

Pose measured_end_effector(const SimWorld& w) {
  return measured_frames(w)[w.params.controller.model.end_effector_frame];
}

Vec3 measured_nozzle_exit(const SimWorld& w) {
  return measured_frames(w)[w.params.controller.model.end_effector_frame - 1].p;
}

double measured_stream_restricted_distance(const SimWorld& w) {
  double best = std::numeric_limits<double>::infinity();
  if (w.restricted_cloud.empty()) return best;
  const FrameSet fk = measured_frames(w);
  const int ee = w.params.controller.model.end_effector_frame;
  const Vec3 spot = fk[ee].p;
  const Vec3 dir = (spot - fk[ee - 1].p).normalized();
  const double q7 = w.app->controller().robot().state().q[kJoints - 1];
  const Vec3 exit = spot - q7 * dir;
  const Vec3 end = exit + std::max(q7, w.params.interlock.stream_reach) * dir;
  for (const MapPoint& p : w.restricted_cloud)
    best = std::min(best, field::closest_point_segment(p.cast<double>(), exit, end).distance);
  return best;
}

SimWorld::SimWorld(const ScenarioOptions& o, std::vector<MapPoint> cloud, const runtime::AppParams& app_params,
                   const SimBoardParams* board_params)
    : opt(o), params(app_params) {
  board = std::make_unique<SimBoard>(board_params != nullptr ? *board_params : default_sim_params(sim_firmware_dir(), opt.seed));
  field::MapConfig mc;
  mc.max_points = cloud.size() + 16;
  auto map = std::make_unique<field::OccupancyMap>(mc);
  const field::LoadReport report = map->load(cloud);
  if (report.status != Status::Ok) throw std::runtime_error("bridge scene refused by the map: " + report.message);
  map_points = report.accepted;
  if (opt.view != nullptr) {
    std::vector<std::array<float, 3>> points(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) points[i] = {cloud[i].x(), cloud[i].y(), cloud[i].z()};
    opt.view->set_map(points);
  }
  std::unique_ptr<field::OccupancyMap> first = std::move(map);
  (void)maps.publish(first);

  std::filesystem::create_directories(opt.out_dir);
  csv_path_ = (std::filesystem::path(opt.out_dir) / "telemetry.csv").string();
  telemetry = std::make_unique<rtos::TelemetryRecorder>(1 << 14);
  telemetry->open(csv_path_);
  app = std::make_unique<runtime::ControlApp>(params, board->haptic(), board->robot(), board->safety(), maps,
                                              telemetry.get());
  app->set_view(opt.view);
  task_.w = this;
  rtos::ScheduleConfig sc;
  sc.period = static_cast<hal::Nanoseconds>(params.dt * 1e9);
  runner_ = std::make_unique<rtos::LockstepRunner>(task_, clock, sc);
  board->power_on(clock.now());
}

SimWorld::~SimWorld() {
  if (opt.view != nullptr) opt.view->detach_coverage();
}

void SimWorld::load_restricted(const std::vector<MapPoint>& points, std::size_t capacity) {
  field::MapConfig mc;  // the main map's grid (the constructor's), a capacity of its own
  mc.max_points = capacity;
  auto map = std::make_unique<field::OccupancyMap>(mc);
  const field::LoadReport report = map->load(points);
  if (report.status != Status::Ok) throw std::runtime_error("restricted points refused by the restricted map: " + report.message);
  restricted_points = report.accepted;
  restricted_cloud = points;
  std::unique_ptr<field::OccupancyMap> first = std::move(map);
  if (!restricted_maps.publish(first)) throw std::runtime_error("restricted map: an earlier map is still in use");
  app->set_restricted_maps(&restricted_maps);
  if (opt.view != nullptr) {  // drawn in their own colour (/vf2/coverage)
    std::vector<std::array<float, 3>> shown(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) shown[i] = {points[i].x(), points[i].y(), points[i].z()};
    opt.view->set_restricted(shown);
  }
}

void SimWorld::load_coverage(const std::vector<MapPoint>& blast_points) {
  coverage = std::make_unique<CoverageMap>(params.coverage);
  const CoverageLoadReport report = coverage->load(blast_points);
  if (report.status != Status::Ok) throw std::runtime_error("blast points refused by the coverage map: " + report.message);
  app->set_coverage(coverage.get());
  if (opt.view != nullptr) opt.view->set_coverage(coverage.get());  // the live view reads its status bytes
}

void SimWorld::SimTask::tick(hal::Nanoseconds now) {
  if (w->script) w->script(now);
  w->board->step_devices(now);
  w->app->tick(now);
  const StepOutput& o = w->app->step_output();
  w->oscillation.step(w->app->stats().ticks, o.qd, o.force_count > 0 && w->app->gates().send_robot_command);
  // Only ticks in which the controller ran (motion or deceleration) a step on the map (SimWorld always publishes
  // one): otherwise step_output() is the last step's or, after Controller::reset (the re-seat on entering
  // Teleop), a default StepOutput with 0.0 clearances and map_present false — not a measurement.
  const bool stepped = w->app->gates().send_robot_command && o.map_present;
  if (stepped && std::isfinite(o.min_self_clearance)) {
    w->min_self_clearance = std::fmin(w->min_self_clearance, o.min_self_clearance);
    if (o.min_self_clearance < 0.0) ++w->self_intrusion_ticks;
  }
  if (stepped && std::isfinite(o.min_platform_clearance)) {
    w->min_platform_clearance = std::fmin(w->min_platform_clearance, o.min_platform_clearance);
    if (o.min_platform_clearance < 0.0) ++w->platform_intrusion_ticks;
  }
}

haptic::OperatorOutput SimWorld::operator_step(haptic::OperatorModel& op) {
  mocks::MockFalcon& falcon = board->falcon_mock();
  const auto& mapping = app->haptic_loop().mapper();
  haptic::OperatorInput in;
  in.felt_force_device = falcon.cartesian_force();
  in.R_world_from_device = mapping.rotation();
  in.origin_world = mapping.state().origin_world;
  in.k_sc = mapping.state().k_sc;
  const haptic::OperatorOutput out = op.step(in, params.dt);
  falcon.set_grip_position(out.grip_device);
  return out;
}

void SimWorld::step_once() { runner_->step(); }

void SimWorld::run(hal::Nanoseconds limit, const std::function<bool(hal::Nanoseconds)>& done) {
  const bool tty = isatty(STDERR_FILENO) != 0;
  hal::Nanoseconds next_status = 0;
  bool stopping = false;
  // --realtime: simulated time t is shown at wall time wall_start + (t − sim_start).
  const hal::Nanoseconds sim_start = clock.now();
  const auto wall_start = std::chrono::steady_clock::now();
  while (clock.now() < limit) {
    if (!stopping && opt.stop_requested != nullptr && opt.stop_requested->load()) {
      app->request(runtime::Request::Stop);
      stopping = true;
    }
    step_once();
    const hal::Nanoseconds now = clock.now();
    if (app->stats().ticks % 1024 == 0) (void)telemetry->drain();  // lockstep: drain in the loop, nothing dropped
    if (opt.view != nullptr && app->stats().ticks % 256 == 0) {
      const auto host = runner_->host_compute();
      opt.view->note_timing(host.p50, host.p99, host.max, runner_->stats().counters.overruns);
    }
    if (opt.realtime) std::this_thread::sleep_until(wall_start + std::chrono::nanoseconds(now - sim_start));
    // Lockstep with a recorder: wait for it (at most 2 s) rather than let its ring overflow.
    for (int i = 0; opt.view != nullptr && !opt.realtime && i < 2000 &&
                    opt.view->recorded_pending() > opt.view->recorded_capacity() / 2;
         ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (opt.live_status && now >= next_status) {
      next_status = now + (tty ? 250 : 5000) * hal::kNsPerMs;
      const auto& st = app->stats();
      const auto host = runner_->host_compute();
      // Nothing measured is said as such: no obstacle point in any field yet is not a clearance of 0 mm.
      char clearance[40];
      if (st.min_clearance < 1e8) std::snprintf(clearance, sizeof clearance, "%7.1f mm", st.min_clearance * 1e3);
      else std::snprintf(clearance, sizeof clearance, "n/a (no obstacle in range)");
      std::fprintf(stderr, "%s[%8.3f s] %-12s ticks %8llu  step p99 %6.1f us  min clearance %s  |F_h| %5.2f N%s",
                   tty ? "\r" : "", static_cast<double>(now) * 1e-9, to_string(app->state()),
                   static_cast<unsigned long long>(st.ticks), static_cast<double>(host.p99) * 1e-3, clearance,
                   app->haptic_output().wrench.force.norm(), tty ? "   " : "\n");
    }
    if (done && done(now)) break;
    if (stopping && (app->state() == SafetyState::EStopLatched || app->state() == SafetyState::Fault)) break;
  }
  if (opt.live_status && tty) std::fprintf(stderr, "\n");
}

void SimWorld::finish(ScenarioSummary& s) {
  const auto& st = app->stats();
  const rtos::ExecutorStats es = runner_->stats();
  const auto host = runner_->host_compute();
  const rtos::TelemetrySummary ts = telemetry->finish();
  s.ticks = st.ticks;
  s.tick_s = params.dt;
  s.control_task_ran = true;
  s.simulated_s = static_cast<double>(clock.now()) * 1e-9;
  s.overruns = es.counters.overruns;
  s.clearance_measured = st.min_clearance < 1e8;
  s.min_clearance_m = s.clearance_measured ? st.min_clearance : 0.0;
  s.intrusions = st.intrusion_ticks;
  s.haptic_force_min_n = st.haptic_force_max > 0.0 ? st.haptic_force_min : 0.0;
  s.haptic_force_max_n = st.haptic_force_max;
  s.estop_presses = st.estop_events;
  s.estop_reaction_ticks = st.estop_reaction_ticks_max;
  s.step_p50_us = static_cast<double>(host.p50) * 1e-3;
  s.step_p99_us = static_cast<double>(host.p99) * 1e-3;
  s.step_max_us = static_cast<double>(host.max) * 1e-3;
  s.mean_ee_speed_mps = st.ee_speed_samples ? st.ee_speed_sum / static_cast<double>(st.ee_speed_samples) : 0.0;
  s.blast_s = st.blast_seconds;
  s.telemetry_records = ts.written;
  s.telemetry_dropped = ts.dropped + ts.write_errors;
  s.telemetry_hash = ts.produced_hash;
  s.telemetry_hashed = true;
  s.final_state = to_string(app->state());
  s.telemetry_csv = ts.path;
  s.summary_json = (std::filesystem::path(opt.out_dir) / "summary.json").string();
  s.self_clearance_measured = min_self_clearance < 1e299;
  s.self_clearance_m = s.self_clearance_measured ? min_self_clearance : 0.0;
  s.self_intrusions = self_intrusion_ticks;
  s.platform_clearance_measured = min_platform_clearance < 1e299;
  s.platform_clearance_m = s.platform_clearance_measured ? min_platform_clearance : 0.0;
  s.platform_intrusions = platform_intrusion_ticks;
  if (s.self_intrusions > 0)
    s.failures.push_back(std::to_string(s.self_intrusions) + " tick(s) with two links of a configured pair inside each other's D_min (self)");
  if (s.platform_intrusions > 0)
    s.failures.push_back(std::to_string(s.platform_intrusions) + " tick(s) with a link inside the platform's D_min");
  s.oscillation_reversals = oscillation.worst_reversals();
  s.oscillation_joint = oscillation.worst_joint();
  s.oscillation_field_ticks = oscillation.field_ticks();
  if (oscillation.oscillating() && !oscillation_expected)
    s.failures.push_back(oscillation_text(oscillation));
  if (s.intrusions > 0) s.failures.push_back(std::to_string(s.intrusions) + " tick(s) with an obstacle point inside D_min");
  if (s.telemetry_dropped > 0) s.failures.push_back(std::to_string(s.telemetry_dropped) + " telemetry record(s) lost");
  if (st.controller_refusals > 0) s.failures.push_back(std::to_string(st.controller_refusals) + " controller step(s) refused");
}

}  // namespace vf2::hil
