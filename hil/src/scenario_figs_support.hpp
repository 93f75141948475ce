#pragma once
// What the chapter 3/4 figure scenarios (fig-3-24-hole, fig-3-27-speed, fig-3-28-orientation,
// fig-4-15-kf) share: the bring-up, PathFollow in legs with a dwell at each end, the arm parked at a
// path's start, several runs (one SimWorld each) folded into one scenario with one telemetry.csv; the
// report file and the scenario's end come from scenario_common.hpp. Private to boards/sim (src/).
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "scenario_common.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/core/path.hpp"

namespace vf2::hil::figs {

using hal::Nanoseconds;
inline constexpr Nanoseconds kMs = hal::kNsPerMs;
inline constexpr Nanoseconds kS = hal::kNsPerSec;

// The bring-up every scenario starts with (as ibeam-blast): the grip pulled out past the Falcon's index
// marks and back (homing), a reset that clears the stop latched at power-up, the dead-man held from
// `enable`, the first motion request at `first_request`.
struct BringUp {
  // (ibeam-blast's 0.6 / 0.8 / 1.0 / 1.2 s, compressed: the Falcon is Active after ≈ 90 ms and the grip
  // passes the index marks (30 mm out) at ≈ 110 ms; the quick runs are mostly bring-up otherwise.)
  Nanoseconds homing_end = 400 * kMs;
  Nanoseconds arm = 450 * kMs;
  Nanoseconds enable = 500 * kMs;
  Nanoseconds first_request = 550 * kMs;
  // The homing grip motion and the reset, for the tick at `now`.
  void tick(SimWorld& w, Nanoseconds now) const;
};

// PathFollow in legs: each leg's path is loaded in Ready, the enable held and PathFollow requested; when
// the path's target reaches its end it rests there for `dwell` (the controller keeps pulling the spot
// to it); then the enable is released (Hold) and a reset brings the controller back to Ready for the
// next leg. A leg whose path is refused, or that does not enter PathFollow within 2 s, ends the run
// with a failure.
struct PathLeg {
  std::vector<Waypoint> points;
  Nanoseconds dwell = 0;
};

class PathLegs {
 public:
  enum class Phase { BringUp, Requesting, Moving, Dwelling, Releasing, Done };
  PathLegs(SimWorld& w, std::vector<PathLeg> legs, BringUp bring_up = {});
  // The world's script: call once per tick, before the control task (SimWorld::script).
  void tick(Nanoseconds now);
  [[nodiscard]] Phase phase() const { return phase_; }
  [[nodiscard]] bool done() const { return phase_ == Phase::Done; }
  [[nodiscard]] std::size_t leg() const { return leg_; }
  [[nodiscard]] std::size_t legs() const { return legs_.size(); }
  // The tick the current leg entered PathFollow.
  [[nodiscard]] Nanoseconds leg_started_at() const { return leg_start_; }
  // Called at the end of each leg's dwell (before the enable is released): measure the leg's result.
  std::function<void(std::size_t leg, Nanoseconds now)> on_leg_end;
  std::vector<std::string> failures;

 private:
  void fail(const std::string& why);
  SimWorld& w_;
  std::vector<PathLeg> legs_;
  BringUp bring_up_;
  Phase phase_ = Phase::BringUp;
  std::size_t leg_ = 0;
  bool enable_ = false;
  bool loaded_ = false;
  Nanoseconds phase_since_ = 0;
  Nanoseconds leg_start_ = 0;
  Nanoseconds finished_at_ = 0;
};

// The arm parked on a target before the run (the core tests' settle on the start, 4 s): the pure core
// controller with the same parameters and the same cloud is stepped toward `targets` for `ticks` ticks
// (init time, no devices). Returns the joints it came to rest at.
[[nodiscard]] JointVec settled_pose(const runtime::AppParams& params, const std::vector<MapPoint>& cloud,
                                    const Targets& targets, int ticks);
// The sim board with the arm (MockDenso's servo) starting at `q`, matching a controller q_initial = q.
[[nodiscard]] SimBoardParams board_parked_at(const ScenarioOptions& opt, const JointVec& q);

// One run of a multi-run scenario: its own SimWorld writing OUT/runs/NAME/telemetry.csv.
[[nodiscard]] ScenarioOptions run_options(const ScenarioOptions& opt, const std::string& run);

struct RunResult {
  std::string name;
  ScenarioSummary summary;          // SimWorld::finish of the run
  bool intrusion_expected = false;  // the run is meant to break through (fig-4-15-kf's violating K_f)
  bool oscillation_expected = false;  // the run is meant to oscillate (fig-4-15-kf's thesis Er, the negative control)
  bool obstacle_seen = false;       // some obstacle came within a field (else the clearance is unknown)
};

// Folds the runs into the scenario summary (ticks, simulated time, overruns, telemetry counts summed;
// clearance (over the runs that saw an obstacle), force range and step times over all runs; the failures each run's SimWorld::finish found,
// named by run) and merges their CSVs into OUT/telemetry.csv with a `run` column first (each part's
// footer kept as a `# run NAME:` comment line), deleting OUT/runs/. The scenario's telemetry hash is
// FNV-1a over the runs' produced hashes in run order.
void combine_runs(const ScenarioOptions& opt, const std::vector<RunResult>& runs, ScenarioSummary& sum);

// Angle between two directions (rad), robust near 0 and π.
[[nodiscard]] double angle_between(const Vec3& a, const Vec3& b);

}  // namespace vf2::hil::figs

namespace vf2::hil::figs {

// One constant-speed PathFollow run on the I-beam web (Figs. 3.26–3.28): the arm parked on the path's
// start (`parked`), the path followed at `speed`, measured after the first second of motion while the
// path's target still moves (as the core tests): the spot's speed error and the stream's orientation
// error against the path's direction.
struct TrackingRun {
  RunResult run;
  double speed = 0.0;                 // m/s, the path's speed
  double mean_speed_error = 0.0;      // mean |‖ṗ_e‖ − speed|, m/s
  double mean_speed = 0.0;            // mean ‖ṗ_e‖, m/s
  double mean_angle_error = 0.0;      // mean angle(⁰n_e, ⁰n_t), rad
  double max_angle_error = 0.0;       // rad
  double max_position_error = 0.0;    // ‖p_e − p_t‖, m
  std::uint64_t samples = 0;
  bool finished = false;              // the path was followed to its end
};
// "12.3 mm" (the smallest over the runs), or "— (no obstacle came within any field)".
[[nodiscard]] std::string clearance_text(const std::vector<TrackingRun>& runs);
// A tracking run's name from its speed (m/s): "v15mm_s". plot_run.py reads the desired speed back from it.
[[nodiscard]] std::string speed_run_name(double speed);
[[nodiscard]] TrackingRun run_tracking(const ScenarioOptions& opt, const std::string& name,
                                       const std::vector<MapPoint>& cloud, const std::vector<Waypoint>& path,
                                       double speed, const JointVec& parked);
// The tracking runs folded into the scenario (combine_runs), and a failure for each run that did not
// follow its `path_word` ("path", "line") to the end or measured nothing.
void combine_tracking_runs(const ScenarioOptions& opt, const std::vector<TrackingRun>& runs,
                           const std::string& path_word, ScenarioSummary& sum);

}  // namespace vf2::hil::figs
