#pragma once
// The blast-valve interlock (issue 20): a small gate after the supervisor that drops the valve enable
// while the blast stream (the ray from the nozzle exit, `stream_reach` long, or to the spot if longer)
// is within `clearance` of a restricted surface, and lets it
// back only once the stream is clear by `clearance + hysteresis`. It never opens the valve: it can only
// take away what the supervisor allowed (SupervisorOutputs::blast_valve), in the same tick.
//
// Measured, or shut: a tick whose stream distance was not computed at the current pose (no step, a refused
// step) while a restricted map is loaded keeps the valve shut; with no restricted map there is nothing to
// keep off and the gate is open. Pure, no allocation, O(1).
#include <cstdint>

namespace vf2 {

struct BlastInterlockConfig {
  bool enabled = true;
  double clearance = 0.05;   // m, restricted_clearance: the stream never this close with the valve open
  double hysteresis = 0.02;  // m, clear again at clearance + hysteresis
  // m, the jet's reach from the nozzle exit that is judged (at least the stream length q7): a spot held in
  // the air by the stream field does not stop the sand. Default: Table 3.1's longest stream, 500 mm.
  double stream_reach = 0.5;
};

struct BlastInterlockInput {
  bool restricted_present = false;  // a restricted map is loaded (with at least one point)
  bool measured = false;            // the distance below is of this tick's commanded pose
  double distance = 0.0;            // m, stream segment → nearest restricted point (+inf when none in reach)
};

class BlastInterlock {
 public:
  explicit BlastInterlock(BlastInterlockConfig cfg = {}) : cfg_(cfg) {}
  // One tick: true = the valve may open (if the supervisor allows it).
  bool step(const BlastInterlockInput& in, bool valve_requested);
  [[nodiscard]] bool blocking() const { return blocking_; }
  // Ticks on which a requested valve was held shut; times the gate closed (open → blocking edges).
  [[nodiscard]] std::uint64_t blocked_ticks() const { return blocked_ticks_; }
  [[nodiscard]] std::uint64_t trips() const { return trips_; }
  [[nodiscard]] const BlastInterlockConfig& config() const { return cfg_; }

 private:
  BlastInterlockConfig cfg_;
  bool blocking_ = false;
  std::uint64_t blocked_ticks_ = 0;
  std::uint64_t trips_ = 0;
};

}  // namespace vf2
