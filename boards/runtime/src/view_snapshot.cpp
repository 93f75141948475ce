#include "vf2/runtime/view_snapshot.hpp"

#include <limits>

#include <Eigen/Geometry>
#include <cmath>

#include "vf2/runtime/control_app.hpp"

namespace vf2::runtime {

namespace {
void put(std::array<double, 3>& out, const Vec3& v) {
  for (int a = 0; a < 3; ++a) out[static_cast<std::size_t>(a)] = v[a];
}
void put_quat(double* out, const Mat3& R) {
  const Eigen::Quaterniond q(R);
  out[0] = q.x();
  out[1] = q.y();
  out[2] = q.z();
  out[3] = q.w();
}
}  // namespace

ViewPublisher::ViewPublisher(hal::Nanoseconds record_period, std::size_t record_capacity)
    : ring_(record_capacity), record_period_(record_period) {}

void ViewPublisher::publish(hal::Nanoseconds now, const ControlApp& app, const SupervisorInputs& in) noexcept {
  ViewSnapshot& s = scratch_;
  const SupervisorOutputs& g = app.gates();
  const StepOutput& o = app.step_output();
  const Controller& c = app.controller();
  const RunStats& st = app.stats();
  s.time_ns = now;
  s.tick = st.ticks;
  s.state = static_cast<std::uint8_t>(g.state);
  s.reason = static_cast<std::uint8_t>(g.reason);
  s.drive_enable = g.drive_enable;
  s.blast_valve = g.blast_valve;
  s.haptic_force_on = g.haptic_force;
  s.motion = g.motion_from_operator;
  s.estop_ok = in.estop_ok;
  s.heartbeat_ok = in.heartbeat_ok;
  s.haptic_ok = in.haptic_ok;
  s.robot_link_ok = in.robot_link_ok;
  s.enable_held = in.enable_held;
  s.robot_error = in.robot_error;
  s.haptic_state = app.devices().haptic_state.load(std::memory_order_relaxed);
  s.robot_health = app.devices().robot_health.load(std::memory_order_relaxed);
  s.robot_commands = st.robot_commands;
  s.estop_events = st.estop_events;
  s.intrusion_ticks = st.intrusion_ticks;
  s.overruns = app.overruns();
  s.timing_known = timing_known_.load(std::memory_order_relaxed);
  s.tick_p50_ns = p50_.load(std::memory_order_relaxed);
  s.tick_p99_ns = p99_.load(std::memory_order_relaxed);
  s.tick_max_ns = max_.load(std::memory_order_relaxed);
  s.runner_overruns = runner_overruns_.load(std::memory_order_relaxed);

  // ⁰T_k of the virtual robot (3.4), frame 0 = the base.
  const FrameSet& fk = c.frames();
  s.frame_count = fk.count < static_cast<int>(kViewFrames) ? fk.count : static_cast<int>(kViewFrames) - 1;
  for (int k = 0; k <= s.frame_count; ++k) {
    auto& f = s.frames[static_cast<std::size_t>(k)];
    for (int a = 0; a < 3; ++a) f[static_cast<std::size_t>(a)] = fk[k].p[a];
    put_quat(&f[3], fk[k].R);
  }
  const field::CapsuleSet& caps = c.config().capsules;
  s.capsule_count = caps.count;
  for (int i = 0; i < caps.count && i < static_cast<int>(kViewCapsules); ++i) {
    ViewCapsule& v = s.capsules[static_cast<std::size_t>(i)];
    Vec3 a, b;
    c.capsule_axis(i, a, b);
    put(v.a, a);
    put(v.b, b);
    v.radius = caps.capsules[static_cast<std::size_t>(i)].radius;
    v.name = caps.capsules[static_cast<std::size_t>(i)].name;
    v.found = o.obstacle_found[static_cast<std::size_t>(i)];
    v.clearance = o.clearance[static_cast<std::size_t>(i)];
    v.force = {0, 0, 0};
  }
  Vec3 f_att = Vec3::Zero(), f_rep = Vec3::Zero();
  bool have_target = false;
  for (int r = 0; r < o.force_count; ++r) {
    const ForceRecord& fr = o.forces[static_cast<std::size_t>(r)];
    const Vec3 f = fr.wrench.tail<3>();
    if (fr.kind == ForceKind::Attractive) {
      f_att += f;
      if (fr.capsule == 0) {  // the spot's target (AF point 1)
        put(s.target, fr.source);
        have_target = true;
      }
      continue;
    }
    f_rep += f;
    if (fr.kind == ForceKind::Repulsive && fr.capsule >= 0 && fr.capsule < s.capsule_count) {
      ViewCapsule& v = s.capsules[static_cast<std::size_t>(fr.capsule)];
      put(v.link_point, fr.point);
      put(v.obstacle_point, fr.source);
      for (int a = 0; a < 3; ++a) v.force[static_cast<std::size_t>(a)] += f[a];
    }
  }
  if (!have_target) put(s.target, app.haptic_output().targets[0]);
  put(s.force_attractive, f_att);
  put(s.force_repulsive, f_rep);
  s.clearance_self = o.min_self_clearance;
  s.clearance_platform = o.min_platform_clearance;

  const auto& mapper = app.haptic_loop().mapper();
  put(s.cursor_world, mapper.state().cursor_world);
  put(s.mapping_origin, mapper.state().origin_world);
  put_quat(s.mapping_rotation.data(), mapper.rotation());
  s.k_sc = mapper.state().k_sc;
  s.mapping_half_size = mapper.params().workspace_radius_m * mapper.state().k_sc;
  const Vec3 f_h = g.haptic_force ? app.haptic_output().wrench.force : Vec3::Zero();
  put(s.force_haptic, f_h);
  s.force_haptic_norm = f_h.norm();
  put(s.ee_position, o.end_effector.p);
  const Vec3 n = o.end_effector.R.col(2);
  put(s.ee_direction, n);
  s.stream_length = o.q[6];
  const bool teleop = g.state == SafetyState::Teleop;
  s.teleop_mode = teleop ? telemetry_code(app.teleop().mode()) : 0;
  s.teleop_stream_length = teleop ? app.teleop().stream_length() : 0.0;
  put(s.nozzle, o.end_effector.p - o.q[6] * n);
  s.map_generation = map_generation_.load(std::memory_order_relaxed);
  s.valve_interlocked = g.valve_interlocked;
  s.restricted_distance = app.restricted_distance();
  s.interlock_trips = st.valve_interlock_trips;
  if (const CoverageMap* cm = app.coverage(); cm != nullptr) {  // the control thread steps it: plain reads
    s.coverage = cm->coverage_fraction();
    s.coverage_voxels = cm->size();
    s.coverage_blasted = cm->blasted();
    s.coverage_over = cm->over_blasted();
    s.coverage_changes = cm->status_changes();
  } else {
    s.coverage = std::numeric_limits<double>::quiet_NaN();
    s.coverage_voxels = s.coverage_blasted = s.coverage_over = s.coverage_changes = 0;
  }

  latest_.store(s);
  if (record_period_ > 0 && now >= next_record_) {
    next_record_ = now + record_period_;
    if (!ring_.try_push(s)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

void ViewPublisher::note_timing(std::int64_t p50_ns, std::int64_t p99_ns, std::int64_t max_ns, std::uint64_t overruns) noexcept {
  p50_.store(p50_ns, std::memory_order_relaxed);
  p99_.store(p99_ns, std::memory_order_relaxed);
  max_.store(max_ns, std::memory_order_relaxed);
  runner_overruns_.store(overruns, std::memory_order_relaxed);
  timing_known_.store(true, std::memory_order_relaxed);
}

void ViewPublisher::set_map(const std::vector<std::array<float, 3>>& points) {
  std::lock_guard<std::mutex> lock(map_mutex_);
  map_.points = points;
  map_.generation = map_generation_.load(std::memory_order_relaxed) + 1;
  map_generation_.store(map_.generation, std::memory_order_release);
}

void ViewPublisher::set_coverage(const CoverageMap* coverage) {
  std::lock_guard<std::mutex> lock(map_mutex_);  // non-RT only: the viewer's readers hold it while they read
  coverage_centres_.clear();
  detached_status_.clear();
  detached_changes_ = 0;
  if (coverage != nullptr) {
    coverage_centres_.reserve(coverage->size());
    for (std::size_t i = 0; i < coverage->size(); ++i) {
      const Vec3 c = coverage->voxel_centre(i);
      coverage_centres_.push_back({static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())});
    }
  }
  coverage_map_ = coverage;
}

void ViewPublisher::detach_coverage() {
  std::lock_guard<std::mutex> lock(map_mutex_);
  if (coverage_map_ == nullptr) return;
  detached_changes_ = coverage_map_->status_changes();
  detached_status_.resize(coverage_map_->size());
  for (std::size_t i = 0; i < detached_status_.size(); ++i) detached_status_[i] = static_cast<std::uint8_t>(coverage_map_->status(i));
  coverage_map_ = nullptr;
}

void ViewPublisher::set_restricted(const std::vector<std::array<float, 3>>& points) {
  std::lock_guard<std::mutex> lock(map_mutex_);
  restricted_points_ = points;
}

ViewCoverage ViewPublisher::coverage() const {
  ViewCoverage v;
  // The lock is the viewer's threads' and the board's (set/detach) only, never the tick's: the tick writes
  // the status bytes, relaxed atomics, without it. Held while reading so the map cannot be detached under us.
  std::lock_guard<std::mutex> lock(map_mutex_);
  v.centres = coverage_centres_;
  v.restricted = restricted_points_;
  if (coverage_map_ == nullptr) {
    if (!detached_status_.empty() && detached_status_.size() == v.centres.size()) {
      v.have_coverage = true;
      v.changes = detached_changes_;
      v.status = detached_status_;
    }
    return v;
  }
  if (coverage_map_->size() != v.centres.size()) return v;
  v.have_coverage = true;
  v.changes = coverage_map_->status_changes();  // acquire first: every change it counts is visible below
  v.status.resize(v.centres.size());
  for (std::size_t i = 0; i < v.status.size(); ++i) v.status[i] = static_cast<std::uint8_t>(coverage_map_->status(i));
  return v;
}

std::uint64_t ViewPublisher::coverage_changes() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return coverage_map_ != nullptr ? coverage_map_->status_changes() : detached_changes_;
}

ViewMap ViewPublisher::map() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return map_;
}

}  // namespace vf2::runtime
