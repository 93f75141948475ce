#pragma once
// What every scenario's run function (scenario_*.cpp) shares at its end: OUT/report.md, and the
// summary's last fields (the wall time, the verdict). Private to boards/sim (src/).
#include <chrono>
#include <cstdio>
#include <string>

#include "vf2/hil/scenario.hpp"

namespace vf2::hil {

// The negative control this run makes (ScenarioOptions::negative_control): "" for the real run, else one of
// the controls scenarios() lists for `sum.name`, which is also recorded in `sum` (summary.json, the print).
// Any other name throws std::invalid_argument naming the scenario and the controls it has.
[[nodiscard]] std::string negative_control(const ScenarioOptions& opt, ScenarioSummary& sum);

// OUT/report.md opened for writing; on failure a failure is recorded in `sum` and null returned.
[[nodiscard]] std::FILE* open_report(const ScenarioOptions& opt, ScenarioSummary& sum);

// The end of every scenario: `report` (from open_report; null when there is none) closed — a failed
// close (the report cut short) is a failure —, the wall time since `wall_start`, passed when no failure
// was found. Returns the finished summary:
//   return finish_scenario(std::move(sum), wall_start, md);
[[nodiscard]] ScenarioSummary finish_scenario(ScenarioSummary sum, std::chrono::steady_clock::time_point wall_start,
                                              std::FILE* report = nullptr);

}  // namespace vf2::hil
