#include "vf2/runtime/control_app.hpp"

#include "vf2/runtime/view_snapshot.hpp"

#include <cmath>
#include <limits>

namespace vf2::runtime {

namespace {
constexpr std::uint32_t bit(Request r) { return 1u << static_cast<unsigned>(r); }

// The stream length's range: the configured one within the model's J7 limits; the nozzle exit to spot
// offset from the end-effector frame (b13 = offset + q7).
TeleopTargetParams teleop_params(const AppParams& p) {
  const RobotModel& m = p.controller.model;
  const JointSpec& j7 = m.joints[static_cast<std::size_t>(kJoints - 1)];
  const FrameSpec& ee = m.frames[static_cast<std::size_t>(m.end_effector_frame - 1)];
  TeleopTargetParams t;
  t.stream_length_min = std::fmax(p.stream_length_min, j7.min);
  t.stream_length_max = std::fmin(p.stream_length_max, j7.max);
  t.stream_offset = ee.slot == JointSlot::B ? ee.b : 0.0;
  t.hold_stream_length = p.hold_stream_length;
  return t;
}
// The controller watches the stream's distance to restricted points as far as the interlock needs it.
ControllerConfig controller_config(const AppParams& p) {
  ControllerConfig c = p.controller;
  c.restricted_watch_radius = std::fmax(c.restricted_watch_radius, p.interlock.clearance + p.interlock.hysteresis);
  c.restricted_watch_reach = std::fmax(c.restricted_watch_reach, p.interlock.stream_reach);
  return c;
}
}  // namespace

ControlApp::ControlApp(const AppParams& params, hal::HapticDevice& haptic, hal::RobotLink& robot,
                       hal::SafetyIo& safety, field::MapExchange& maps, rtos::TelemetryRecorder* telemetry)
    : p_(params),
      haptic_(haptic),
      robot_(robot),
      safety_(safety),
      maps_(maps),
      telemetry_(telemetry),
      supervisor_(params.supervisor),
      interlock_(params.interlock),
      controller_(controller_config(params)),
      haptic_loop_(params.haptic),
      teleop_(teleop_params(params)),
      overrun_window_(params.overrun_budget) {
  (void)path_.set_speed(params.path_speed);
  const hal::SafetyIoStatus s = safety_.configure();  // opens the CAN channel; retried in tick() if it fails
  safety_configured_ = s == hal::SafetyIoStatus::Ok;
  devices_.safety_status.store(static_cast<std::uint8_t>(s), std::memory_order_relaxed);
}

void ControlApp::request(Request r) { requests_.fetch_or(bit(r), std::memory_order_relaxed); }

Status ControlApp::load_path(const Waypoint* points, std::size_t count) { return path_.load(points, count); }

void ControlApp::service_haptic(hal::Nanoseconds now, bool& ok, bool& fresh) {
  ok = false;
  fresh = false;
  switch (haptic_.state()) {
    case hal::HapticState::Unconfigured:
    case hal::HapticState::Configuring: {
      // Nothing on the bus (unplugged, powered off): look again every device_retry, not every tick
      // (a USB scan per millisecond costs the loop its deadlines).
      if (now < haptic_retry_at_) return;
      const hal::HapticResult r = haptic_.configure(now);  // Pending while the firmware loads
      devices_.haptic_result.store(static_cast<std::uint8_t>(r), std::memory_order_relaxed);
      if (r == hal::HapticResult::DeviceNotFound || r == hal::HapticResult::IoError) haptic_retry_at_ = now + p_.device_retry;
      return;
    }
    case hal::HapticState::Inactive:
      devices_.haptic_result.store(static_cast<std::uint8_t>(haptic_.activate(now)), std::memory_order_relaxed);
      return;
    case hal::HapticState::Fault:
      ++stats_.haptic_faults;
      (void)haptic_.deactivate(now);  // back to Unconfigured: configure again next tick
      return;
    case hal::HapticState::Active: {
      const hal::HapticResult r = haptic_.read(now, sample_);
      devices_.haptic_result.store(static_cast<std::uint8_t>(r), std::memory_order_relaxed);
      ok = r == hal::HapticResult::Ok && sample_.health.connected;
      fresh = ok && sample_.fresh;
      return;
    }
  }
}

bool ControlApp::map_fits_grid(const field::OccupancyMap& m) const {
  const field::MapConfig& have = m.config();
  const field::MapConfig& want = p_.map_grid;
  constexpr double kTol = 1e-9;  // m: the same grid read once in mm and once in m
  return (have.bounds_min - want.bounds_min).cwiseAbs().maxCoeff() <= kTol &&
         (have.bounds_max - want.bounds_max).cwiseAbs().maxCoeff() <= kTol &&
         std::fabs(have.voxel_size - want.voxel_size) <= kTol && m.size() <= want.max_points;
}

// The robot heads for the targets that reached it, not for the pose just commanded: after a late reply it can
// still be on its way to an old one while the command turned back (fault campaign seeds 503 and 836, delayed
// replies). So each joint's excursion is the span from the report to every target it can have been heading
// for since it was sampled: the one in force when the previous report's request left the host (a report is
// sampled after its own request arrived, so the target it was heading for then was sent no earlier), every one
// sent since, and the pose just commanded (next on the wire).
bool ControlApp::report_excursion(const hal::ArmJoints& reported, JointVec& excursion) const {
  const JointVec& commanded = controller_.robot().state().q;
  for (std::size_t j = 0; j < hal::kArmJoints; ++j)
    excursion[static_cast<int>(j)] = std::fabs(commanded[static_cast<int>(j)] - reported[j]);
  const std::uint64_t kept = std::min<std::uint64_t>(sent_count_, sent_.size());
  for (std::uint64_t i = 0; i < kept; ++i) {
    const SentTarget& t = sent_[(sent_count_ - 1 - i) % sent_.size()];
    for (std::size_t j = 0; j < hal::kArmJoints; ++j)
      excursion[static_cast<int>(j)] = std::fmax(excursion[static_cast<int>(j)], std::fabs(t.q[j] - reported[j]));
    if (t.at < report_window_from_) return true;  // the target in force when the window opened: included
  }
  return sent_count_ <= sent_.size();  // every target since the start is on record
}

haptic::RobotFeedback ControlApp::robot_feedback() const {
  const FrameSet& fk = controller_.frames();
  haptic::RobotFeedback fb;
  const int ee = p_.controller.model.end_effector_frame;
  fb.p_e1 = fk[ee].p;
  fb.p_e2 = fk[ee - 1].p;
  fb.p_e3 = fk[ee - 2].p;
  fb.R_e = fk[ee].R;
  fb.v_e1 = controller_.output().end_effector_velocity;
  return fb;
}

void ControlApp::tick(hal::Nanoseconds now) {
  ++tick_index_;
  ++stats_.ticks;

  // 1. Devices: lifecycle steps and non-blocking I/O.
  // A device that could not be opened (unplugged, interface down) is tried again every device_retry:
  // hot-plug without a restart, and without arming (the supervisor still needs a reset).
  if (!safety_configured_ && now >= safety_retry_at_) {
    safety_retry_at_ = now + p_.device_retry;
    const hal::SafetyIoStatus s = safety_.configure();
    safety_configured_ = s == hal::SafetyIoStatus::Ok;
    devices_.safety_status.store(static_cast<std::uint8_t>(s), std::memory_order_relaxed);
  }
  if (safety_configured_ && !safety_activated_) {
    const hal::SafetyIoStatus s = safety_.activate(now);
    safety_activated_ = s == hal::SafetyIoStatus::Ok;
    devices_.safety_status.store(static_cast<std::uint8_t>(s), std::memory_order_relaxed);
  }
  if (safety_activated_) devices_.safety_status.store(static_cast<std::uint8_t>(safety_.poll(now)), std::memory_order_relaxed);
  const hal::SafetyInputs& si = safety_.inputs();
  devices_.safety_heartbeat.store(si.node_heartbeat_healthy, std::memory_order_relaxed);
  devices_.enable_switch.store(si.enable_switch, std::memory_order_relaxed);
  bool haptic_ok = false, fresh = false;
  service_haptic(now, haptic_ok, fresh);
  devices_.haptic_state.store(static_cast<std::uint8_t>(haptic_.state()), std::memory_order_relaxed);
  if (!link_activated_ && now >= robot_retry_at_) {
    const hal::LinkResult r = robot_.activate(now);
    link_activated_ = r == hal::LinkResult::Ok;
    if (!link_activated_) robot_retry_at_ = now + p_.device_retry;
    devices_.robot_open.store(static_cast<std::uint8_t>(r), std::memory_order_relaxed);
  }
  robot_.poll(now);
  const hal::LinkHealth health = robot_.health(now);
  devices_.robot_health.store(static_cast<std::uint8_t>(health), std::memory_order_relaxed);
  const hal::RobotFeedback& fb = robot_.feedback();

  // 2. The supervisor's view of the world.
  const std::uint32_t req = requests_.exchange(0, std::memory_order_relaxed);
  if (req & bit(Request::Reset)) (void)safety_.reset_latch(now);
  if (fresh) last_fresh_ns_ = now;
  const std::uint64_t injected = injected_overruns_.load(std::memory_order_relaxed);
  overrun_window_.observe(now, injected > runner_overruns_ ? injected : runner_overruns_);
  const field::OccupancyMap* const current_map = maps_.begin_tick();
  if (current_map != checked_map_) {  // a map handed over (at start or swapped in): once per map
    checked_map_ = current_map;
    map_ok_ = !p_.check_map_grid || current_map == nullptr || map_fits_grid(*current_map);
  }
  SupervisorInputs in;
  in.config_valid = p_.config_valid && map_ok_;
  config_problem_ = !p_.config_valid ? "the configuration did not pass validation"
                    : !map_ok_        ? "the map's grid or size differs from the configuration's [map]"
                                      : "";
  in.estop_ok = !si.estop;
  in.heartbeat_ok = si.node_heartbeat_healthy;
  in.haptic_ok = haptic_ok;
  in.haptic_homed = haptic_ok && sample_.homed;
  in.robot_link_ok = health == hal::LinkHealth::Healthy || health == hal::LinkHealth::RobotError;
  if (health == hal::LinkHealth::RobotError) in.robot_error = robot_.last_robot_error() != 0 ? robot_.last_robot_error() : 1u;
  in.overrun_budget_exceeded = overrun_window_.exceeded(now);
  const SafetyState current = supervisor_.state();
  in.command_stale = current == SafetyState::PathFollow ? path_.size() < 2
                                                         : now - last_fresh_ns_ > p_.haptic_stale_after;
  in.enable_held = haptic_ok && (sample_.buttons & p_.enable_buttons) != 0 && (!p_.enable_switch_used || si.enable_switch);
  const JointVec& qd = controller_.robot().state().qd;
  in.robot_at_rest = qd.cwiseAbs().maxCoeff() < p_.at_rest_speed && !fb.status.moving;
  in.request_reset = (req & bit(Request::Reset)) != 0;
  in.request_teleop = (req & bit(Request::Teleop)) != 0;
  in.request_path = (req & bit(Request::Path)) != 0;
  in.request_pause = (req & bit(Request::Pause)) != 0;
  in.request_resume = (req & bit(Request::Resume)) != 0;
  in.request_stop = (req & bit(Request::Stop)) != 0;
  gates_ = supervisor_.step(in, p_.dt);
  const SafetyState state = gates_.state;
  state_.store(static_cast<std::uint8_t>(state), std::memory_order_relaxed);

  // 3. Closed loop (§4.5.3.2): re-seat the virtual robot on the measured joints while the arm is not
  // being driven by the operator; in motion the virtual robot leads and the arm follows.
  if (fb.count != last_feedback_count_) {
    last_feedback_count_ = fb.count;
    report_window_from_ = report_request_at_;
    report_request_at_ = fb.received_at - fb.cycle_time;
    if (p_.reseat_on_feedback && (state == SafetyState::Ready || state == SafetyState::Hold)) {
      JointVec q = controller_.robot().state().q;
      for (std::size_t j = 0; j < hal::kArmJoints; ++j) q[static_cast<int>(j)] = fb.q[j];
      if (controller_.robot().reseat(q, true) == Status::Ok) {
        ++stats_.reseats;
        restricted_stale_ = true;  // the stream moved with the re-seat: measured again at the next step
      }
    }
  }

  // 4. Motion: the operator's cursor (Teleop), the planned path (PathFollow) or a controlled stop.
  const field::OccupancyMap* map = current_map;
  const field::OccupancyMap* restricted = restricted_maps_ != nullptr ? restricted_maps_->begin_tick() : nullptr;
  if (restricted != restricted_seen_) {
    restricted_seen_ = restricted;
    restricted_stale_ = true;
  }
  StepInput step_in;
  step_in.dt = p_.dt;
  bool run_controller = false;
  bool haptic_valid = false;
  if (state == SafetyState::Teleop) {
    // Entering Teleop the stream length held is where J7 is now.
    if (prev_state_ != SafetyState::Teleop) teleop_.reset(controller_.robot().state().q[kJoints - 1]);
    const bool stream_button = (sample_.buttons & p_.stream_button) != 0;
    haptic::DeviceSample ds;
    ds.position = sample_.position_m;
    ds.orientation = sample_.orientation.toRotationMatrix();  // read by the 6-DOF path only
    // The stream-length button also locks the spot and hands the cursor the nozzle exit (4.8)–(4.10).
    ds.grip_button = (sample_.buttons & p_.orientation_button) != 0 || stream_button;
    haptic_loop_.set_stream_length(teleop_.exit_to_spot());  // l_s of (4.17)
    haptic_out_ = haptic_loop_.step(ds, robot_feedback(), p_.dt);
    if (haptic_out_.status == Status::Ok && haptic_out_.fault == haptic::ForceFault::None) {
      step_in.targets = teleop_.update(haptic_out_, stream_button,
                                       end_effector_direction(p_.controller.model, controller_.frames()));
      run_controller = true;
      haptic_valid = true;
    }
  } else if (state == SafetyState::PathFollow) {
    const PathTarget t = path_.advance(p_.dt);
    step_in.targets.mode = TargetMode::PositionOrientation;
    step_in.targets.point = t.target.position;
    step_in.targets.direction = t.target.direction;
    step_in.targets.stream_length = t.target.stream_length;
    run_controller = true;
  } else if (gates_.decelerate) {
    // Category 1: no attraction (target = where the spot is), damping brings the robot to rest while
    // the repulsive fields stay active.
    step_in.targets.mode = TargetMode::Position;
    step_in.targets.point = controller_.frames()[p_.controller.model.end_effector_frame].p;
    run_controller = true;
  }
  if (!run_controller) {
    // Keep the cursor seated on the spot so the next Teleop starts with a relaxed spring.
    haptic_loop_.place_cursor(controller_.frames()[p_.controller.model.end_effector_frame].p);
  }
  if (run_controller) {
    targets_ = step_in.targets;
    const StepOutput& o = controller_.step(step_in, map, restricted);
    if (o.status != Status::Ok) ++stats_.controller_refusals;
    restricted_stale_ = !o.restricted_checked;
  }
  maps_.end_tick();

  // 4b. The blast-valve interlock: the stream against the restricted points — the smaller of its distance
  // at the pose just commanded and a lower bound for the real arm wherever it is since it last reported
  // (Controller::measured_stream_restricted_distance, with the joints' excursion from report_excursion).
  // The arm lags the virtual robot, so the commanded stream alone can be clear while the real nozzle is at
  // the panel (issue 20).
  // It can only take the valve away, in this tick (the output below is written after it).
  const bool restricted_loaded = restricted != nullptr && restricted->size() > 0;
  const StepOutput& so = controller_.output();
  interlock_distance_ = so.stream_restricted_distance;
  if (restricted_loaded && !restricted_stale_) {
    if (fb.count == 0) {
      restricted_stale_ = true;  // no pose reported yet: the real stream is not known, the valve stays shut
    } else {
      JointVec q = controller_.robot().state().q;
      for (std::size_t j = 0; j < hal::kArmJoints; ++j) q[static_cast<int>(j)] = fb.q[j];
      JointVec excursion = JointVec::Zero();
      const double real_arm = report_excursion(fb.q, excursion)
                                  ? controller_.measured_stream_restricted_distance(q, excursion, *restricted)
                                  : std::numeric_limits<double>::quiet_NaN();
      if (std::isnan(real_arm)) restricted_stale_ = true;  // not a pose: unknown, shut
      else interlock_distance_ = std::fmin(interlock_distance_, real_arm);
    }
  }
  if (restricted_maps_ != nullptr) restricted_maps_->end_tick();
  BlastInterlockInput bi;
  bi.restricted_present = restricted_loaded;
  bi.measured = !restricted_stale_;
  bi.distance = interlock_distance_;
  const bool valve_requested = gates_.blast_valve;
  if (!interlock_.step(bi, valve_requested) && valve_requested) {
    gates_.blast_valve = false;
    gates_.valve_interlocked = true;
    gates_.valve_reason = SafetyReason::RestrictedSurface;
  }
  stats_.valve_interlock_ticks = interlock_.blocked_ticks();
  stats_.valve_interlock_trips = interlock_.trips();

  // 5. Outputs, each gated by the supervisor.
  if (gates_.send_robot_command) {
    if (robot_held_) {
      robot_.resume(now);
      robot_held_ = false;
    }
    const JointVec& q = controller_.robot().state().q;
    for (std::size_t j = 0; j < hal::kArmJoints; ++j) last_command_[j] = q[static_cast<int>(j)];
    if (robot_.set_target(last_command_) == hal::LinkResult::Ok) {
      ++stats_.robot_commands;
      sent_[sent_count_ % sent_.size()] = SentTarget{now, last_command_};
      ++sent_count_;
    }
  } else if (!robot_held_ && link_activated_) {
    robot_.hold(now);
    robot_held_ = true;
  }
  hal::HapticCommand cmd;
  if (gates_.haptic_force && haptic_valid) cmd.force_n = haptic_out_.wrench.force;
  if (haptic_.state() == hal::HapticState::Active) (void)haptic_.write(now, cmd);
  const bool blast = gates_.blast_valve && p_.blast_valve_allowed;
  (void)safety_.set_outputs(hal::SafetyOutputRequest{gates_.drive_enable, blast});

  // 6. Figures and telemetry.
  const StepOutput& o = controller_.output();
  bool intrusion = false;
  for (int c = 0; c < p_.controller.capsules.count; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (!o.obstacle_found[i]) continue;
    stats_.min_clearance = std::fmin(stats_.min_clearance, o.clearance[i]);
    if (o.clearance[i] < 0.0) intrusion = true;
  }
  if (intrusion) ++stats_.intrusion_ticks;
  if (gates_.haptic_force && haptic_valid) {
    const double f = cmd.force_n.norm();
    stats_.haptic_force_min = std::fmin(stats_.haptic_force_min, f);
    stats_.haptic_force_max = std::fmax(stats_.haptic_force_max, f);
  }
  if (state == SafetyState::Teleop || state == SafetyState::PathFollow) {
    stats_.ee_speed_sum += o.end_effector_speed;
    ++stats_.ee_speed_samples;
  }
  if (blast) stats_.blast_seconds += p_.dt;  // the valve actually opened (not under the development override)
  // Coverage: the footprint of the stream while the valve output is on (the value just written to the
  // safety I/O), from the real arm as the interlock judges it (4b): FK of the joints it last reported
  // (J1–J6; J7, the stream length, is the virtual robot's — no sensor measures it). The arm lags the
  // virtual robot, so the commanded pose would credit steel the nozzle has not reached yet. Before the
  // first report (or a link that reports none, or a non-finite report) the commanded pose, counted in
  // coverage_commanded_ticks. Bounded (one FK, ≤ max_voxels_per_step voxels), no allocation.
  if (coverage_ != nullptr && blast) {
    const JointVec& q_virtual = controller_.robot().state().q;
    Vec3 spot = o.end_effector.p;
    Vec3 direction = o.end_effector.R.col(2);
    bool measured = false;
    if (fb.count > 0) {
      JointVec q = q_virtual;
      for (std::size_t j = 0; j < hal::kArmJoints; ++j) q[static_cast<int>(j)] = fb.q[j];
      if (q.allFinite() && forward_kinematics(p_.controller.model, q, coverage_fk_) == Status::Ok) {
        const int ee = p_.controller.model.end_effector_frame;
        spot = coverage_fk_[ee].p;
        direction = coverage_fk_[ee].R.col(2);
        measured = true;
      }
    }
    if (!measured) ++stats_.coverage_commanded_ticks;
    const CoverageTick ct = coverage_->step(spot, direction, q_virtual[kJoints - 1], true, p_.dt);
    if (ct.status != Status::Ok) ++stats_.coverage_refusals;
    if (ct.blasting) ++stats_.coverage_ticks;
    if (ct.visited > stats_.coverage_visited_max) stats_.coverage_visited_max = ct.visited;
  }
  if (restricted_loaded && bi.measured) {
    ++stats_.restricted_measured_ticks;
    stats_.min_restricted_distance = std::fmin(stats_.min_restricted_distance, interlock_distance_);
    if (blast && interlock_distance_ < p_.interlock.clearance) ++stats_.valve_open_near_restricted_ticks;
  }
  const bool estop = !in.estop_ok;
  if (estop && !estop_prev_) {
    ++stats_.estop_events;
    estop_since_tick_ = tick_index_;
    estop_reacting_ = true;
  }
  estop_prev_ = estop;
  if (estop_reacting_ && !gates_.blast_valve && !gates_.haptic_force && !gates_.motion_from_operator) {
    const std::uint64_t reaction = tick_index_ - estop_since_tick_;
    if (reaction > stats_.estop_reaction_ticks_max) stats_.estop_reaction_ticks_max = reaction;
    estop_reacting_ = false;
  }
  if (telemetry_ != nullptr) record(now, in, run_controller ? &step_in.targets : nullptr);
  if (view_ != nullptr) view_->publish(now, *this, in);
  prev_state_ = state;
}

double ControlApp::restricted_distance() const {
  return restricted_seen_ != nullptr && !restricted_stale_ ? interlock_distance_ : std::numeric_limits<double>::quiet_NaN();
}

void ControlApp::record(hal::Nanoseconds now, const SupervisorInputs& in, const Targets* stepped) {
  rtos::TelemetryRecord r;
  const StepOutput& o = controller_.output();
  r.time_ns = now;
  r.tick = tick_index_ - 1;
  r.supervisor_state = static_cast<std::uint8_t>(gates_.state);
  r.mode = static_cast<std::uint8_t>(gates_.reason);
  r.flags = static_cast<std::uint16_t>((gates_.drive_enable ? 1u : 0u) | (gates_.blast_valve ? 2u : 0u) |
                                       (gates_.haptic_force ? 4u : 0u) | (gates_.send_robot_command ? 8u : 0u) |
                                       (in.estop_ok ? 0u : 16u) | (in.enable_held ? 32u : 0u) |
                                       (gates_.valve_interlocked ? 64u : 0u));
  r.overruns = static_cast<std::uint32_t>(overrun_window_.total());
  const JointState& js = controller_.robot().state();
  for (std::size_t j = 0; j < 7; ++j) {
    r.q[j] = js.q[static_cast<int>(j)];
    r.qd[j] = js.qd[static_cast<int>(j)];
    r.joint_force[j] = o.torque[static_cast<int>(j)];
    r.q_command[j] = j < hal::kArmJoints ? last_command_[j] : js.q[6];
  }
  for (std::size_t k = 0; k < r.target.size() && k < haptic_out_.targets.size(); ++k)
    for (int a = 0; a < 3; ++a) r.target[k][static_cast<std::size_t>(a)] = haptic_out_.targets[k][a];
  if (gates_.state == SafetyState::PathFollow) {
    const PathTarget t = path_.current();
    for (int a = 0; a < 3; ++a) r.target[0][static_cast<std::size_t>(a)] = t.target.position[a];
    r.target_stream_length = t.target.stream_length;
  } else if (gates_.state == SafetyState::Teleop) {
    r.target_stream_length = teleop_.stream_length();
    r.teleop_mode = telemetry_code(teleop_.mode());
  }
  Vec3 f_att = Vec3::Zero(), f_rep = Vec3::Zero();
  for (int i = 0; i < o.force_count; ++i) {
    const ForceRecord& fr = o.forces[static_cast<std::size_t>(i)];
    if (fr.kind == ForceKind::Attractive) f_att += fr.wrench.tail<3>();
    else f_rep += fr.wrench.tail<3>();
  }
  const Vec3 cursor_world = haptic_loop_.mapper().state().cursor_world;
  for (std::size_t a = 0; a < 3; ++a) {
    const int ai = static_cast<int>(a);
    r.cursor_device[a] = sample_.position_m[ai];
    r.cursor_world[a] = cursor_world[ai];
    r.force_attractive[a] = f_att[ai];
    r.force_repulsive[a] = f_rep[ai];
    r.force_haptic[a] = gates_.haptic_force ? haptic_out_.wrench.force[ai] : 0.0;
  }
  // The blasting spot as of the controller's last step (its pose holds while the controller does not
  // step); its speed and the desired stream direction only for a tick that stepped (NaN otherwise).
  constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();
  const bool has_direction = stepped != nullptr && stepped->mode != TargetMode::Position;
  for (std::size_t a = 0; a < 3; ++a) {
    const int ai = static_cast<int>(a);
    r.ee_position[a] = o.end_effector.p[ai];
    r.ee_direction[a] = o.end_effector.R(ai, 2);
    r.target_direction[a] = has_direction ? stepped->direction[ai] : kNotComputed;
  }
  r.ee_speed = stepped != nullptr ? o.end_effector_speed : kNotComputed;
  double min_c = 1e9;
  for (std::size_t c = 0; c < r.clearance_link.size(); ++c) {
    r.clearance_link[c] = c < static_cast<std::size_t>(p_.controller.capsules.count) && o.obstacle_found[c] ? o.clearance[c] : 1e9;
    min_c = std::fmin(min_c, r.clearance_link[c]);
  }
  r.clearance_self = o.min_self_clearance;
  r.clearance_platform = o.min_platform_clearance;
  r.clearance_min = std::fmin(min_c, std::fmin(o.min_self_clearance, o.min_platform_clearance));
  r.clearance_restricted = restricted_distance();
  r.coverage = coverage_ != nullptr ? coverage_->coverage_fraction() : std::numeric_limits<double>::quiet_NaN();
  (void)telemetry_->record(r);
}

}  // namespace vf2::runtime

namespace vf2::runtime {

AppParams app_params_from(const config::LoadResult& loaded) {
  AppParams p = app_params_from(loaded.config);
  p.config_valid = loaded.ok();
  return p;
}

AppParams app_params_from(const config::Config& c) {
  AppParams p;
  p.config_valid = true;  // the caller's promise (see the header); the LoadResult overload checks it
  p.check_map_grid = true;
  p.map_grid = c.map;
  p.controller.model = c.robot;
  p.controller.capsules = c.capsules;
  p.controller.platform = c.platform;
  p.controller.vf2 = c.vf2.params;
  p.controller.nearest = c.vf2.nearest;
  p.haptic.device = c.haptic.device;
  p.haptic.three_dof = c.haptic.three_dof;
  p.haptic.six_dof = c.haptic.six_dof;
  p.haptic.limits = c.haptic.limits;
  p.haptic.workspace = c.workspace.params;
  p.haptic.hfsc = c.hfsc.params;
  p.dt = c.haptic.period_s;
  // The grip buttons' roles ([haptic], numbers from 1; the reader checked them distinct and on the device).
  p.enable_buttons = 1u << static_cast<unsigned>(c.haptic.deadman_button - 1);
  p.orientation_button = 1u << static_cast<unsigned>(c.haptic.orientation_button - 1);
  p.stream_button = 1u << static_cast<unsigned>(c.haptic.stream_button - 1);
  p.supervisor = c.safety.supervisor;
  p.interlock = c.restricted.interlock;
  p.coverage = c.coverage;
  p.overrun_budget = static_cast<std::uint32_t>(c.safety.overrun_budget_per_s);
  p.enable_switch_used = c.safety_io.enable_switch_wired;
  return p;
}

}  // namespace vf2::runtime
