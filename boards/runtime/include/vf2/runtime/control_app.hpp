#pragma once
// The control task: one tick of the whole controller (DESIGN.md §3), over hal/ interfaces so the same
// code runs on the bridge PC (real drivers, real-time runner) and on the sim board (mocks, lockstep).
//
//   safety poll → haptic read → robot-link poll → supervisor (gates) → haptic loop (mapping, springs,
//   HFSC, limits) or PathFollow → Controller::step (VF², FC, dynamics) → robot command → haptic write
//   → safety outputs → telemetry.
//
// Every driver call is non-blocking, so one real-time thread polls all three devices; separate device
// threads would add hand-offs without lowering latency on this 2-core PC (see boards/README.md).
// Operator requests (reset, teleop, path, pause, resume) arrive from other threads through atomics.
#include <array>
#include <atomic>
#include <limits>
#include <cstdint>

#include "vf2/core/blast_interlock.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/coverage.hpp"
#include "vf2/core/field/map_exchange.hpp"
#include "vf2/core/haptic/haptic_loop.hpp"
#include "vf2/core/path.hpp"
#include "vf2/core/supervisor.hpp"
#include "vf2/hal/haptic_device.hpp"
#include "vf2/hal/robot_link.hpp"
#include "vf2/hal/safety_io.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/telemetry.hpp"
#include "vf2/runtime/overrun_window.hpp"
#include "vf2/runtime/teleop_targets.hpp"

namespace vf2::runtime {

class ViewPublisher;  // view_snapshot.hpp

struct AppParams {
  ControllerConfig controller{};
  haptic::HapticLoopParams haptic{};
  SupervisorConfig supervisor{};
  // The blast-valve interlock against restricted surfaces ([restricted]; blast_interlock.hpp). It acts
  // only when the control task is given a restricted map (ControlApp::set_restricted_maps).
  BlastInterlockConfig interlock{};
  // [coverage] (issue 20): how the board builds the CoverageMap it hands over (ControlApp::set_coverage).
  CoverageConfig coverage{};
  double dt = 1e-3;                       // s, the control period
  std::uint32_t enable_buttons = 0x1;     // dead-man: any of these grip buttons held = enable
  std::uint32_t orientation_button = 0x2; // 3-DOF orientation control (4.8–4.10) while held
  std::uint32_t stream_button = 0x4;      // 3-DOF stream length (J7) set by the cursor while held (teleop_targets.hpp)
  hal::Nanoseconds haptic_stale_after = 20 * hal::kNsPerMs;  // no fresh sample this long = stale command
  std::uint32_t overrun_budget = 10;      // overruns within one second that stop the robot
  bool reseat_on_feedback = true;         // closed loop: re-seat the virtual robot on measured joints (§4.5.3.2)
  double at_rest_speed = 0.01;            // rad/s (and m/s on J7): below this on every joint = at rest
  double path_speed = 0.035;              // m/s, PathFollow's constant speed (§3.7.2.2)
  double path_stream_length = 0.25;       // m
  // The stream length (q7 of J7) Teleop holds or the operator sets stays within these (m; Table 3.1's
  // J7 range, narrowed further by the model's own J7 limits).
  double stream_length_min = 0.1;
  double stream_length_max = 0.5;
  // Teleop's position mode holds J7 at the operator's stream length (teleop_targets.hpp; boards/README.md);
  // false: the thesis's (3.30), J7 moves with the spot.
  bool hold_stream_length = true;
  // The result of validating the configuration these parameters came from (load_config(...).ok()).
  // false (the default: nothing validated) keeps the supervisor out of every powered state: Fault.
  bool config_valid = false;
  // The map grid the configuration was validated with ([map]). When set, every map the control task
  // is handed (at start or swapped in later) must have this grid (bounds, voxel size) and fit its
  // max_points; any other map makes the configuration invalid for this run: Fault.
  bool check_map_grid = false;
  field::MapConfig map_grid{};
  // false: the blast valve output stays off whatever the supervisor allows (the bridge PC's
  // development override runs an unsigned configuration: motion may be tested, blasting may not).
  bool blast_valve_allowed = true;
  // The safety node's enable switch (a second dead-man, [safety_io] enable_switch): when used, the
  // operator's enable is the Falcon's dead-man button AND this switch; when not used (not wired), the
  // Falcon's button alone. See boards/README.md.
  bool enable_switch_used = false;
  // A device that failed to open is tried again after this long (hot-plug, without arming).
  hal::Nanoseconds device_retry = 500 * hal::kNsPerMs;
};

// The devices as the control task last saw them: written by the control task every tick, read by any
// thread (the daemon's monitor names a device that fails). Codes only: the drivers' error texts belong
// to the real-time thread.
struct DeviceStatus {
  std::atomic<std::uint8_t> haptic_state{0};   // hal::HapticState
  std::atomic<std::uint8_t> haptic_result{0};  // hal::HapticResult of the last configure/activate/read
  std::atomic<std::uint8_t> robot_open{0};     // hal::LinkResult of the last activate (Ok once open)
  std::atomic<std::uint8_t> robot_health{1};   // hal::LinkHealth
  std::atomic<std::uint8_t> safety_status{1};  // hal::SafetyIoStatus of the last configure/activate/poll
  std::atomic<bool> safety_heartbeat{false};
  std::atomic<bool> enable_switch{false};      // the safety node's enable input
};

enum class Request : std::uint8_t { Reset, Teleop, Path, Pause, Resume, Stop };

// Figures of a run that the daemon's summary and the safety checks need.
struct RunStats {
  std::uint64_t ticks = 0;
  std::uint64_t intrusion_ticks = 0;   // ticks with an obstacle point inside any D_min
  double min_clearance = 1e9;          // m, smallest capsule clearance seen (negative = intrusion)
  double haptic_force_min = 1e9;       // N, range of ‖F_h‖ while the force was enabled
  double haptic_force_max = 0.0;
  std::uint64_t estop_events = 0;      // e-stop inputs after the chain had been healthy
  std::uint64_t estop_reaction_ticks_max = 0;  // input seen → all outputs gated, worst case
  std::uint64_t controller_refusals = 0;       // ticks whose Controller::step refused its input
  std::uint64_t haptic_faults = 0;
  std::uint64_t reseats = 0;
  std::uint64_t robot_commands = 0;
  double ee_speed_sum = 0.0;           // for the mean end-effector speed in Teleop/PathFollow
  std::uint64_t ee_speed_samples = 0;
  double blast_seconds = 0.0;
  // Restricted surfaces (issue 20), as the control task sees them (its commanded pose):
  std::uint64_t valve_interlock_ticks = 0;   // ticks the interlock held shut a valve the supervisor allowed
  std::uint64_t valve_interlock_trips = 0;   // times it closed
  std::uint64_t valve_open_near_restricted_ticks = 0;  // valve output on with the stream inside the clearance (must stay 0)
  std::uint64_t restricted_measured_ticks = 0;         // ticks with the stream distance measured
  double min_restricted_distance = 1e9;      // m, smallest stream ↔ restricted distance measured (1e9: none in reach)
  // Coverage (issue 20): ticks whose footprint was accumulated (valve open, coverage map set), and the most
  // voxels one tick tested (against CoverageMap::max_voxels_per_step, the bound known at load).
  std::uint64_t coverage_ticks = 0;
  std::uint32_t coverage_visited_max = 0;
  std::uint64_t coverage_refusals = 0;       // ticks whose footprint was refused (non-finite pose)
  std::uint64_t coverage_commanded_ticks = 0;  // footprint ticks fed from the commanded pose (no usable report yet)
};

class ControlApp final : public rtos::Task {
 public:
  ControlApp(const AppParams& params, hal::HapticDevice& haptic, hal::RobotLink& robot, hal::SafetyIo& safety,
             field::MapExchange& maps, rtos::TelemetryRecorder* telemetry = nullptr);

  void tick(hal::Nanoseconds now) override;

  // Any thread: queued for the next tick.
  void request(Request r);
  // The runner's counters before this tick, on the runner's thread (both runners, every tick): the
  // overruns the supervisor's budget counts (a sliding one-second window, overrun_window.hpp).
  void begin_cycle(const rtos::CycleCounters& before) noexcept override { runner_overruns_ = before.overruns; }
  // Fault injection (tools/vf2hil) and tests, any thread: a cumulative overrun count; the task counts
  // the larger of it and the runner's own (so an injected burst adds to what the runner reports).
  void set_overruns(std::uint64_t cumulative) { injected_overruns_.store(cumulative, std::memory_order_relaxed); }
  [[nodiscard]] const DeviceStatus& devices() const { return devices_; }
  // The overrun count the budget saw at the last tick.
  [[nodiscard]] std::uint64_t overruns() const { return overrun_window_.total(); }
  // Why the configuration is invalid in this run ("" = valid): the loader's verdict or a map refused.
  [[nodiscard]] const char* config_problem() const { return config_problem_; }
  // PathFollow's path (init or while not in PathFollow).
  [[nodiscard]] Status load_path(const Waypoint* points, std::size_t count);

  [[nodiscard]] SafetyState state() const { return static_cast<SafetyState>(state_.load(std::memory_order_relaxed)); }
  [[nodiscard]] const SupervisorOutputs& gates() const { return gates_; }
  [[nodiscard]] const StepOutput& step_output() const { return controller_.output(); }
  [[nodiscard]] const haptic::HapticLoopOutput& haptic_output() const { return haptic_out_; }
  [[nodiscard]] const haptic::HapticLoop& haptic_loop() const { return haptic_loop_; }
  // Teleop's interaction mode and the stream length it holds (teleop_targets.hpp).
  [[nodiscard]] const TeleopTargets& teleop() const { return teleop_; }
  // The targets of the controller's last step (Teleop, PathFollow or the controlled stop).
  [[nodiscard]] const Targets& last_targets() const { return targets_; }
  [[nodiscard]] const RunStats& stats() const { return stats_; }
  [[nodiscard]] const Controller& controller() const { return controller_; }
  [[nodiscard]] const PathFollower& path() const { return path_; }
  [[nodiscard]] hal::ArmJoints last_command() const { return last_command_; }
  [[nodiscard]] const hal::HapticSample& haptic_sample() const { return sample_; }
  // The operator's view (tools/viewer): when set (init, before the runner starts), every tick ends with
  // a lock-free snapshot into it (ViewPublisher::publish). nullptr = no view.
  void set_view(ViewPublisher* view) { view_ = view; }
  // The restricted points (a second map, on the same grid): the blast stream's field and the valve
  // interlock. Init, before the runner starts; nullptr = none (no stream field, the interlock open).
  void set_restricted_maps(field::MapExchange* restricted) { restricted_maps_ = restricted; }
  [[nodiscard]] const BlastInterlock& interlock() const { return interlock_; }
  // What the interlock judged this tick: the stream ↔ restricted distance (m), NaN when not measured
  // (no restricted map, a stale pose) — the telemetry's clearance_restricted.
  [[nodiscard]] double restricted_distance() const;
  // The blast surface's coverage (issue 20), built by the board from the map's `blast` points: every tick
  // the valve output is on, the spot's footprint adds its dwell, in the tick
  // (vf2bench `coverage` measured it beside the controller step: tools/vf2bench/README.md), placed by FK of
  // the joints the arm last reported (the commanded pose until the first report). Init, before
  // the runner starts; nullptr = no coverage. Read it (report()) only when the runner has stopped.
  void set_coverage(CoverageMap* coverage) { coverage_ = coverage; }
  [[nodiscard]] const CoverageMap* coverage() const { return coverage_; }

 private:
  void service_haptic(hal::Nanoseconds now, bool& ok, bool& fresh);
  // `stepped`: the targets of this tick's controller step, null when the controller did not step.
  void record(hal::Nanoseconds now, const SupervisorInputs& in, const Targets* stepped);
  haptic::RobotFeedback robot_feedback() const;
  [[nodiscard]] bool map_fits_grid(const field::OccupancyMap& m) const;
  // 4b: how far each of J1–J6 can have moved since the robot sampled `reported` (the excursion of
  // Controller::measured_stream_restricted_distance). False when the targets needed are no longer on record.
  [[nodiscard]] bool report_excursion(const hal::ArmJoints& reported, JointVec& excursion) const;

  AppParams p_;
  hal::HapticDevice& haptic_;
  hal::RobotLink& robot_;
  hal::SafetyIo& safety_;
  field::MapExchange& maps_;
  field::MapExchange* restricted_maps_ = nullptr;
  CoverageMap* coverage_ = nullptr;
  rtos::TelemetryRecorder* telemetry_;
  ViewPublisher* view_ = nullptr;

  Supervisor supervisor_;
  BlastInterlock interlock_;
  Controller controller_;
  haptic::HapticLoop haptic_loop_;
  PathFollower path_;
  TeleopTargets teleop_;
  Targets targets_{};
  SupervisorOutputs gates_{};
  haptic::HapticLoopOutput haptic_out_{};
  hal::HapticSample sample_{};
  hal::ArmJoints last_command_{};
  // The targets handed to the robot link, newest at sent_count_ - 1 (4b's excursion bound for the real arm):
  // 512 ticks. A report whose window reaches further back leaves the real stream unknown (valve shut).
  struct SentTarget {
    hal::Nanoseconds at = 0;
    hal::ArmJoints q{};
  };
  std::array<SentTarget, 512> sent_{};
  std::uint64_t sent_count_ = 0;
  hal::Nanoseconds report_request_at_ = 0;   // when the request of the current report left the host
  hal::Nanoseconds report_window_from_ = 0;  // …of the report before it: the robot's target since then is on record

  std::atomic<std::uint32_t> requests_{0};
  std::atomic<std::uint64_t> injected_overruns_{0};
  std::uint64_t runner_overruns_ = 0;
  OverrunWindow overrun_window_;
  std::atomic<std::uint8_t> state_{0};
  const field::OccupancyMap* checked_map_ = nullptr;
  const field::OccupancyMap* restricted_seen_ = nullptr;
  FrameSet coverage_fk_{};  // scratch: FK of the reported joints for the coverage footprint
  bool restricted_stale_ = true;  // the stream distance is not of the current pose (reseat, new map, no step yet)
  // m, what the interlock judged this tick (4b: commanded pose, and the real arm's bound)
  double interlock_distance_ = std::numeric_limits<double>::infinity();
  bool map_ok_ = true;
  const char* config_problem_ = "";
  DeviceStatus devices_;
  hal::Nanoseconds safety_retry_at_ = 0;
  hal::Nanoseconds haptic_retry_at_ = 0;
  hal::Nanoseconds robot_retry_at_ = 0;
  bool safety_configured_ = false;
  hal::Nanoseconds last_fresh_ns_ = 0;
  std::uint64_t tick_index_ = 0;
  std::uint64_t last_feedback_count_ = 0;
  bool estop_prev_ = true;  // the stop latched at power-up is not an e-stop event
  std::uint64_t estop_since_tick_ = 0;
  bool estop_reacting_ = false;
  bool robot_held_ = false;
  bool link_activated_ = false;
  bool safety_activated_ = false;
  SafetyState prev_state_ = SafetyState::Boot;
  RunStats stats_{};
};

}  // namespace vf2::runtime

#include "vf2/config/config.hpp"

namespace vf2::runtime {
// The application parameters a configuration gives (robot, capsules, platform, VF², haptic, workspace,
// HFSC, safety, the map grid): what the bridge_pc board runs, and what the sim can run from a file.
// config_valid is the loader's verdict.
[[nodiscard]] AppParams app_params_from(const config::LoadResult& loaded);
// The same for a configuration the caller has already checked with load_config(...).ok() (config_valid
// = true); prefer the LoadResult overload, which cannot get this wrong.
[[nodiscard]] AppParams app_params_from(const config::Config& c);
}  // namespace vf2::runtime
