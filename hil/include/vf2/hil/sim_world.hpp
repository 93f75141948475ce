#pragma once
// What every sim scenario is made of: the board, the map, the control task, telemetry, the lockstep
// runner, and a per-tick script (the simulated operator and the fault schedule).
#include <functional>
#include <memory>
#include <vector>

#include "vf2/hil/oscillation.hpp"
#include "vf2/hil/scenario.hpp"
#include "vf2/hil/board.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/telemetry.hpp"
#include "vf2/runtime/control_app.hpp"

namespace vf2::hil {

// The controller parameters the sim scenarios start from (the thesis robot, its capsules and fields).
[[nodiscard]] runtime::AppParams default_app_params();

// The end-effector as the robot has it, measured through the drivers: FK of the joints the mock robot
// controller reports (its servo, what the $J commands made of it) with the stream length J7 of the
// controller (the stream is not a robot joint). p = the spot, R.col(2) = the stream direction (3.26).
class SimWorld;
[[nodiscard]] Pose measured_end_effector(const SimWorld& w);
// The nozzle exit (the stream axis's start, frame end_effector − 1) on the same measured joints.
[[nodiscard]] Vec3 measured_nozzle_exit(const SimWorld& w);

// The blast stream of the arm as the mock robot reports it (measured_end_effector, J7 the controller's
// stream length) against the world's restricted points (SimWorld::load_restricted), by brute force over
// them — independent of the controller's map query: the distance of the ray the interlock judges (nozzle
// exit → max(q7, stream_reach) along the stream) to the nearest restricted point; +inf with none loaded.
[[nodiscard]] double measured_stream_restricted_distance(const SimWorld& w);

class SimWorld {
 public:
  // `board` defaults to default_sim_params(sim_firmware_dir(), opt.seed).
  SimWorld(const ScenarioOptions& opt, std::vector<MapPoint> cloud, const runtime::AppParams& params = default_app_params(),
           const SimBoardParams* board = nullptr);
  // Hands the view its last coverage picture (ViewPublisher::detach_coverage) before the CoverageMap goes.
  ~SimWorld();

  // Runs ticks until `limit` (simulated) or until `done(now)` is true after a tick. Honors
  // opt.stop_requested with a category 1 stop. Prints the live status line.
  void run(hal::Nanoseconds limit, const std::function<bool(hal::Nanoseconds)>& done);
  // The simulated operator's tick: it sees the workspace mapping and feels the mock Falcon's force,
  // and its hand moves the grip. Returns what the operator model did.
  haptic::OperatorOutput operator_step(haptic::OperatorModel& op);
  // The restricted surfaces (issue 20): a second map of these points on the same grid, handed to the
  // control task (the stream field and the blast-valve interlock). Before run(); throws when the map
  // refuses them (capacity, with the numbers).
  void load_restricted(const std::vector<MapPoint>& points, std::size_t capacity);
  // The blast surface's coverage (issue 20): a CoverageMap of these points with params.coverage, handed to
  // the control task. Before run(); throws when the map refuses them (capacity, with the numbers).
  void load_coverage(const std::vector<MapPoint>& blast_points);
  // One tick (script, mocks, control task) without the telemetry drain: what the allocation test counts.
  void step_once();
  [[nodiscard]] const rtos::LockstepRunner& runner() const { return *runner_; }
  // Fills the common fields of the summary and closes the telemetry.
  void finish(ScenarioSummary& s);

  ScenarioOptions opt;
  runtime::AppParams params;
  std::unique_ptr<SimBoard> board;
  field::MapExchange maps;
  field::MapExchange restricted_maps;
  std::size_t restricted_points = 0;
  std::vector<MapPoint> restricted_cloud;  // a copy, for the measurements outside the controller
  std::unique_ptr<CoverageMap> coverage;   // the control task's (load_coverage), read after the run
  std::unique_ptr<rtos::TelemetryRecorder> telemetry;
  std::unique_ptr<runtime::ControlApp> app;
  hal::ManualClock clock;
  std::function<void(hal::Nanoseconds)> script;
  // Sustained oscillation in a field (oscillation.hpp), fed after every tick; finish() fails the run on it
  // unless `oscillation_expected` (a negative control that must oscillate, e.g. fig-4-15-kf's thesis Er).
  OscillationMonitor oscillation;
  bool oscillation_expected = false;
  // Self and platform clearance (StepOutput's min_self / min_platform_clearance, +inf when none), every tick.
  double min_self_clearance = 1e300, min_platform_clearance = 1e300;
  std::uint64_t self_intrusion_ticks = 0, platform_intrusion_ticks = 0;
  std::size_t map_points = 0;

 private:
  struct SimTask final : rtos::Task {
    SimWorld* w = nullptr;
    void tick(hal::Nanoseconds now) override;
    // The runner's counters reach the control task exactly as on the bridge PC, where the task is the
    // ControlApp itself: before every tick, on the runner's thread.
    void begin_cycle(const rtos::CycleCounters& before) noexcept override { w->app->begin_cycle(before); }
  };
  SimTask task_;
  std::unique_ptr<rtos::LockstepRunner> runner_;
  std::string csv_path_;
};

}  // namespace vf2::hil
