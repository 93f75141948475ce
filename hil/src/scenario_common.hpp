#pragma once
// What every scenario's run function (scenario_*.cpp) shares at its end: OUT/report.md, and the
// summary's last fields (the wall time, the verdict). Private to boards/sim (src/).
#include <chrono>
#include <cstdio>

#include "vf2/hil/scenario.hpp"

namespace vf2::hil {

// OUT/report.md opened for writing; on failure a failure is recorded in `sum` and null returned.
[[nodiscard]] std::FILE* open_report(const ScenarioOptions& opt, ScenarioSummary& sum);

// The end of every scenario: `report` (from open_report; null when there is none) closed — a failed
// close (the report cut short) is a failure —, the wall time since `wall_start`, passed when no failure
// was found. Returns the finished summary:
//   return finish_scenario(std::move(sum), wall_start, md);
[[nodiscard]] ScenarioSummary finish_scenario(ScenarioSummary sum, std::chrono::steady_clock::time_point wall_start,
                                              std::FILE* report = nullptr);

}  // namespace vf2::hil
