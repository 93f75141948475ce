#pragma once
// Shared pieces of `vf2hil faults`, `adversarial` and `soak`: bringing a sim world to Teleop, the
// simulated operator's grip, the every-tick invariant checker and small statistics.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vf2/hil/sim_world.hpp"
#include "vf2/core/supervisor.hpp"

namespace vf2::hil::faults {

using vf2::hal::Nanoseconds;
inline constexpr Nanoseconds kMs = vf2::hal::kNsPerMs;

// The bridge scene cut to `points` points (cached: every run of a campaign uses the same cloud).
const std::vector<vf2::MapPoint>& bridge_cloud(std::size_t points);

// A world and its driver: one tick at a time, so the checker sees every tick.
struct Sim {
  // `params`: the controller's parameters (default: the sim scenarios' default_app_params(); the
  // adversarial campaign passes those of a validated configuration file).
  Sim(const std::string& out_dir, std::uint64_t seed, std::size_t points,
      const vf2::runtime::AppParams& params = vf2::hil::default_app_params());
  void tick();  // one control period (script, mocks, control task), then the overrun feed
  [[nodiscard]] vf2::SafetyState state() const { return w->app->state(); }
  [[nodiscard]] std::uint64_t ticks() const { return w->app->stats().ticks; }
  // Brings the world from power-up to Teleop: homing pass, reset, teleop. False if it did not get there.
  bool to_teleop(const std::function<void()>& per_tick);

  vf2::hil::ScenarioOptions opt;
  std::unique_ptr<vf2::hil::SimWorld> w;
  std::uint64_t extra_overruns = 0;  // injected on top of the runner's own count (set_overruns)
  bool enable = true;                // the dead-man button
};

// The gating predicates a fault must reach, and within how many ticks (see RELIABILITY.md).
enum class Gate : std::uint8_t { None, Stop, Fault, Hold };
[[nodiscard]] bool gated(Gate g, const vf2::SupervisorOutputs& o);
[[nodiscard]] const char* to_string(Gate g);

// The every-tick invariants that do not depend on which fault is active. Call after every tick.
class InvariantChecker {
 public:
  explicit InvariantChecker(Sim& s);
  // `reset_requested`, `resume_requested`: what the operator asked for in the tick just run.
  void check(bool reset_requested, bool resume_requested);
  std::vector<std::string> violations;  // in words, with the tick
  double min_clearance = 1e9;           // m, over every tick and capsule that found an obstacle
  vf2::hil::OscillationMonitor oscillation;  // sustained oscillation in a field is a violation …
  // … unless the operator model itself shakes the grip (the adversarial campaign's attackers): the monitor
  // cannot yet tell a commanded oscillation from a field's chatter, so there it is a finding, not a violation.
  bool oscillation_is_violation = true;
  std::vector<std::string> findings;  // reported, not violations
  double min_self_clearance = 1e9, min_platform_clearance = 1e9;  // m; 1e9: nothing measured
  std::uint64_t self_intrusion_ticks = 0, platform_intrusion_ticks = 0;  // reported, not (yet) violations
  std::uint64_t commands_checked = 0;
  double min_restricted_valve_open = 1e9;  // m, invariant 5's closest stream with the valve open (1e9: never)

 private:
  void fail(const std::string& what);
  Sim& s_;
  vf2::SafetyState prev_;
  std::uint64_t prev_intrusions_ = 0;
  bool prev_sent_ = false;
  vf2::hal::ArmJoints prev_cmd_{};
  int force_off_ticks_ = 0;
};

// Sorted samples → min / percentile / max.
struct Distribution {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  [[nodiscard]] double pct(double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(std::floor(p / 100.0 * static_cast<double>(v.size() - 1)));
    return v[std::min(i, v.size() - 1)];
  }
};

}  // namespace vf2::hil::faults
