#pragma once
// restricted-panel (issue 20): the simulated operator blasts the I-beam web next to a plywood panel
// (restricted), then an adversarial operator aims its raster at the panel itself. Measured on the wires:
// the blast-valve bit of every RPDO the mock safety node receives, against the stream of the arm as the
// mock robot reports its joints. The map is imported from a PCD with a label field.
#include <cstdint>

#include "vf2/hil/scenario.hpp"

namespace vf2::hil {

struct RestrictedPanelVariant {
  bool stream_field = true;  // [restricted] stream_field
  bool interlock = true;     // [restricted] interlock
  bool adversary = true;     // the second phase: the raster over the panel
};

// The scenario with these protections (the registered `restricted-panel` is all on). Its figures include
// valve_open_near_restricted_ticks (the criterion, must be 0), min_spot_restricted_mm and
// min_stream_restricted_valve_open_mm (wire-side), valve_interlock_trips/ticks (the controller's count).
[[nodiscard]] ScenarioSummary run_restricted_panel_variant(const ScenarioOptions& opt, const RestrictedPanelVariant& v);

}  // namespace vf2::hil
