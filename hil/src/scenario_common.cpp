#include "scenario_common.hpp"

#include <filesystem>
#include <string>

namespace vf2::hil {

std::FILE* open_report(const ScenarioOptions& opt, ScenarioSummary& sum) {
  const std::string path = (std::filesystem::path(opt.out_dir) / "report.md").string();
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) sum.failures.push_back("report.md could not be written to " + path);
  return f;
}

ScenarioSummary finish_scenario(ScenarioSummary sum, std::chrono::steady_clock::time_point wall_start,
                                std::FILE* report) {
  // (The report's own "Result:" line was written from the failures found before this one.)
  if (report != nullptr && std::fclose(report) != 0) sum.failures.push_back("report.md could not be written (closing it failed)");
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  sum.passed = sum.failures.empty();
  return sum;
}

}  // namespace vf2::hil
