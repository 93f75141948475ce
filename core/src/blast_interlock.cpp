#include "vf2/core/blast_interlock.hpp"

namespace vf2 {

bool BlastInterlock::step(const BlastInterlockInput& in, bool valve_requested) {
  bool block = blocking_;
  if (!cfg_.enabled || !in.restricted_present) {
    block = false;
  } else if (!in.measured || !(in.distance == in.distance)) {  // not computed, or NaN: shut
    block = true;
  } else if (in.distance < cfg_.clearance) {
    block = true;
  } else if (in.distance >= cfg_.clearance + cfg_.hysteresis) {
    block = false;
  }  // in the hysteresis band: as before
  if (block && !blocking_) ++trips_;
  blocking_ = block;
  if (block && valve_requested) ++blocked_ticks_;
  return !block;
}

}  // namespace vf2
