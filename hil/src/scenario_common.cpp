#include "scenario_common.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>

namespace vf2::hil {

std::string negative_control(const ScenarioOptions& opt, ScenarioSummary& sum) {
  if (opt.negative_control.empty()) return {};
  const ScenarioInfo* info = find_scenario(sum.name);
  std::string known;
  if (info != nullptr)
    for (const NegativeControl& c : info->negative_controls) {
      if (c.name == opt.negative_control) {
        sum.negative_control = c.name;
        return c.name;
      }
      known += (known.empty() ? "" : ", ") + c.name;
    }
  throw std::invalid_argument(sum.name + ": no negative control '" + opt.negative_control + "' (" +
                              (known.empty() ? std::string("it has none") : "it has: " + known) + ")");
}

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
