#pragma once
// coverage-raster (issue 20): PathFollow blasts a selected region of the I-beam web's `blast` face along a
// raster whose rows are spaced from the spot's footprint (make_coverage_raster); the coverage it reaches
// is measured on the wires (the mock node's valve bit, the mock robot's joints) with a CoverageMap of its
// own, beside the control task's.
#include <string>

#include "vf2/hil/scenario.hpp"

namespace vf2::hil {

struct CoverageRasterVariant {
  double overlap = 0.3;       // rows 2·r·(1 − overlap) apart at most; < 0 leaves gaps (negative control)
  bool valve_allowed = true;  // false: the valve output never opens (negative control)
};

// The scenario with these settings (the registered `coverage-raster` is the default; its negative controls
// "spacing-wider" = overlap −0.5, rows 3 r apart, and "valve-gated"). Figures: coverage_percent (the
// region's, on the wires: the criterion, ≥ 95 %), controller_coverage_percent (the control task's, the same
// region), largest_unblasted_mm2, over_blast_percent, row_spacing_mm, footprint_radius_mm.
[[nodiscard]] ScenarioSummary run_coverage_raster_variant(const ScenarioOptions& opt, const CoverageRasterVariant& v);

}  // namespace vf2::hil
