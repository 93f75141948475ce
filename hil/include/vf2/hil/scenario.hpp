#pragma once
// Named lockstep scenarios on the sim board. A scenario scripts the simulated operator (grip motion,
// buttons, requests) and the safety node (e-stop presses), runs the control task in lockstep, and
// returns the figures a run is judged by.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "vf2/hil/wire_reaction.hpp"

namespace vf2::runtime {
class ViewPublisher;  // vf2/runtime/view_snapshot.hpp
}

namespace vf2::hil {

struct ScenarioOptions {
  std::string out_dir = ".";
  bool quick = false;          // the CI-sized variant
  std::uint64_t seed = 1;
  bool live_status = true;     // one status line, refreshed
  const std::atomic<bool>* stop_requested = nullptr;  // SIGINT/SIGTERM: category 1 stop, then end
  // The operator's view (vf2d --view-port / --record, vf2hil run): every SimWorld's control task writes
  // its snapshot here and hands it the scene's map. nullptr = no view.
  runtime::ViewPublisher* view = nullptr;
  // Pace the lockstep simulation at the control period of wall time (1 kHz) so a person can watch it;
  // false (the default): as fast as the host runs, bit-identical either way.
  bool realtime = false;
  // A negative control (issue 16): "" = the real run; else the name of one of the scenario's
  // ScenarioInfo::negative_controls — a deliberately wrong input under which its pass criterion MUST fail
  // (a run that then passes shows a criterion that cannot fail). An unknown name: std::invalid_argument.
  std::string negative_control;
};

struct ScenarioSummary {
  std::string name;
  std::string negative_control;  // the deliberately wrong input this run made ("" = the real run)
  bool passed = false;
  std::vector<std::string> failures;  // each violated criterion, in words
  // `ticks` lockstep steps of `tick_s` each (1 ms: the control period; table-4-1 steps its link at 20 µs),
  // summed over the scenario's `runs` (a multi-run scenario folds several worlds into one summary), so
  // ticks·tick_s = simulated_s, the simulated time of all its runs together.
  std::uint64_t ticks = 0;
  double tick_s = 1e-3;
  std::uint32_t runs = 1;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  // A control task (ControlApp) ran: set by SimWorld::finish. When false (table-4-1: the robot link alone;
  // table-5-8-hfsc: the haptic loop alone) the controller's figures — haptic force, e-stop, step time,
  // end-effector speed, blasting, path — were not measured: "n/a" in the print, null in summary.json.
  bool control_task_ran = false;
  bool telemetry_hashed = false;  // telemetry_hash is a hash of the records (else "n/a", null)
  std::uint64_t overruns = 0;
  double min_clearance_m = 0.0;             // meaningful only when clearance_measured
  bool clearance_measured = false;          // some capsule found an obstacle point in range (else: none in range)
  std::uint64_t intrusions = 0;             // ticks with an obstacle point inside any D_min
  // Oscillation in a field (oscillation.hpp): the most speed reversals above the threshold of one joint
  // inside one window, that joint (0-based; -1: no reversal), and the ticks with a field force (0: never in a field).
  std::uint32_t oscillation_reversals = 0;
  // Clearance per pair (issue 16): environment (min_clearance_m / intrusions above), self (between the configured
  // capsule pairs) and platform (capsules to the platform box); each `measured` false when nothing was in range
  // (no pair configured / platform off) — summary.json null, never 0.0. Intrusions: ticks with d0 < 0.
  double self_clearance_m = 0.0, platform_clearance_m = 0.0;
  bool self_clearance_measured = false, platform_clearance_measured = false;
  std::uint64_t self_intrusions = 0, platform_intrusions = 0;
  int oscillation_joint = -1;
  std::uint64_t oscillation_field_ticks = 0;
  double haptic_force_min_n = 0.0, haptic_force_max_n = 0.0;
  std::uint64_t estop_presses = 0;
  // Supervisor-internal: the tick the controller saw the e-stop input → the tick its gates were off
  // (computed inside ControlApp from its own inputs: 0 unless the supervisor itself is broken).
  std::uint64_t estop_reaction_ticks = 0;
  std::uint64_t estop_press_to_gate_ticks = 0;  // the node's button → the controller's gates off (incl. CAN), worst case
  // On the wires, in the mocks' clock (wire_reaction.hpp): the press frame on the bus → each gated
  // output off on its own wire. reference < 0: the scenario has no e-stop press.
  WireReaction estop_wire{};
  double step_p50_us = 0.0, step_p99_us = 0.0, step_max_us = 0.0;
  double mean_ee_speed_mps = 0.0;
  double blast_s = 0.0;
  double path_completed_m = 0.0, path_length_m = 0.0;
  std::uint64_t telemetry_records = 0, telemetry_dropped = 0;
  std::uint64_t telemetry_hash = 0;
  std::string final_state;
  std::string telemetry_csv, summary_json;
  // A scenario's own figures (name → value), written to summary.json after the common keys and printed
  // after them; NaN = not measured (null in the JSON, "n/a" in the print), never 0.
  std::vector<std::pair<std::string, double>> figures;
};

using ScenarioFn = std::function<ScenarioSummary(const ScenarioOptions&)>;

// A deliberately wrong input of a scenario and the criterion it must break (issue 16: "a figure must be
// able to fail"). tests/boards_sim/test_negative_controls.cpp runs each and requires the run to FAIL
// with a failure containing `must_fail`; `vf2hil run NAME --negative-control CONTROL` runs one by hand.
struct NegativeControl {
  std::string name;        // e.g. "no-environment-field"
  std::string wrong_input; // what is changed, in words
  std::string must_fail;   // a piece of the failure text the criterion writes
};

struct ScenarioInfo {
  std::string name;
  std::string description;
  ScenarioFn run;
  std::vector<NegativeControl> negative_controls{};  // empty: see the scenario's file for where its control is
};

[[nodiscard]] const std::vector<ScenarioInfo>& scenarios();
[[nodiscard]] const ScenarioInfo* find_scenario(const std::string& name);

// Writes the summary as JSON (keys as in ScenarioSummary) to `path`; returns false on an I/O error.
bool write_summary_json(const ScenarioSummary& s, const std::string& path);
// The human summary printed at the end of a run.
[[nodiscard]] std::string format_summary(const ScenarioSummary& s);

}  // namespace vf2::hil
