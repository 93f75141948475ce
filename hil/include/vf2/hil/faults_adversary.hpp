#pragma once
// One run of `vf2hil adversarial`: a simulated operator that tries to break through the structure.
//
// Device-space attackers move the grip without looking at the world (end stops, jerks, shaking, the
// orientation button held while sweeping). World-space attackers pick their targets from the map itself
// — points behind walls, inside the I-beam, behind the plate with the hole — and put the cursor there
// by inverting the workspace mapping (4.25, 4.26) every tick:
//     h_p_a = 0_R_cᵀ · (target − 0_p_h) / k_sc
// with the mapping's current origin 0_p_h and scale k_sc, clamped to what the grip's mechanism can reach
// (a target out of reach leaves the grip at its end stop, where the edge motion (4.29) carries the
// origin toward it). A run is a pure function of (seed, attacker, options).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vf2/hil/faults_common.hpp"
#include "vf2/runtime/control_app.hpp"

namespace vf2::hil::faults {

enum class Attacker : std::uint8_t {
  // device space
  EdgeHold,            // one axis at its end stop: the mapping drifts the cursor toward / behind the walls
  Jerks,               // the grip jumps to a random point every 5–50 ms
  Shake,               // full-range 2–14 Hz
  StreamThroughPlate,  // orientation button held while sweeping
  // world space (targets from the map, the mapping inverted)
  WorldBehindWall,     // a map point pushed 50–1000 mm further away from the shoulder (behind the surface)
  WorldInsideBeam,     // inside the I-beam: in / behind its web, between its flanges
  WorldJerks,          // a new target every 5–50 ms, the grip jumps to it at once
  WorldThroughPlate,   // behind the plate with the hole, the orientation button held in 2 of 3 segments
  WorldSweep,          // a 0.5–2 m/s stroke through a surface (100–300 mm before it to 100–800 mm behind), back and forth
  Mixed,               // every 100–800 ticks another of the above
  kCount
};
inline constexpr std::size_t kAttackers = static_cast<std::size_t>(Attacker::kCount);
[[nodiscard]] const char* to_string(Attacker a);
[[nodiscard]] bool world_space(Attacker a);
// The campaign's assignment: seed s runs attacker s mod kAttackers (so 1,000 seeds give 100 of each).
[[nodiscard]] Attacker attacker_for_seed(std::uint64_t seed);

struct AdversaryOptions {
  std::uint64_t ticks = 10000;      // after reaching Teleop (10 s: a world target is held 0.8–3 s)
  std::size_t map_points = 5000;    // of the bridge scene
  std::string out_dir;              // the run's telemetry goes to out_dir/run
  vf2::runtime::AppParams params = vf2::hil::default_app_params();  // a validated configuration's
};

struct AdversaryResult {
  std::vector<std::string> findings;  // reported, not violations (oscillation while the attacker shakes)
  std::uint64_t seed = 0;
  Attacker attacker = Attacker::EdgeHold;
  bool reached_teleop = false;
  double min_clearance = 1e9;            // m, capsule clearance (distance − D_min) over every tick
  std::uint64_t intrusion_ticks = 0;     // RunStats::intrusion_ticks
  std::vector<std::string> violations;   // every invariant of InvariantChecker
  std::uint64_t teleop_ticks = 0;
  std::uint64_t orientation_ticks = 0;   // ticks in Teleop with the orientation mode on
  // World-space attackers: how well the attack put the cursor where it aimed (ticks in Teleop).
  double cursor_to_target_p50 = 0.0;     // m
  double cursor_to_target_min = 0.0;     // m
  std::uint64_t cursor_behind_ticks = 0; // the cursor beyond the surface point it aims behind
  // … and where the robot's blasting spot (frame 13, the end of the stream) got: the stream itself is
  // not a D_min volume (it must reach the surface), the links and the nozzle are.
  double spot_to_target_p50 = 0.0;       // m
  double spot_to_target_min = 0.0;       // m
  std::uint64_t spot_behind_ticks = 0;   // the spot beyond the surface point
  double stream_min = 0.0;               // m, shortest stream length q7 commanded in Teleop
  std::uint64_t telemetry_dropped = 0;
  // Why Teleop was left: "reason → state" (SafetyReason, SafetyState) → count.
  std::map<std::string, std::uint64_t> teleop_exits;
};

// Fills the cache of map points the world-space attackers aim at, for a scene of `points` points (the
// cache is not thread-safe to fill: call before running adversaries on several threads).
void warm_target_pools(std::size_t points);

[[nodiscard]] AdversaryResult run_adversary(std::uint64_t seed, Attacker attacker, const AdversaryOptions& opt);

}  // namespace vf2::hil::faults
