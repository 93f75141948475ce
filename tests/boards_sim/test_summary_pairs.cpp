// summary.json's clearance per pair and oscillation (issue 16): null where nothing was measured, never 0.0.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vf2/hil/scenario.hpp"

namespace {
std::string json_of(const vf2::hil::ScenarioSummary& s) {
  const std::string path = (std::filesystem::temp_directory_path() / "vf2_summary_pairs.json").string();
  REQUIRE(vf2::hil::write_summary_json(s, path));
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("summary.json: clearance per pair, null where no pair / platform / obstacle was in range") {
  vf2::hil::ScenarioSummary s;
  s.name = "pairs";
  s.self_clearance_measured = true;
  s.self_clearance_m = 0.0123;
  s.self_intrusions = 2;
  const std::string j = json_of(s);
  CHECK_THAT(j, Catch::Contains("\"clearance\": {\"environment\": {\"min_m\": null, \"intrusion_ticks\": 0}, "
                                "\"self\": {\"min_m\": 0.012300, \"intrusion_ticks\": 2}, "
                                "\"platform\": {\"min_m\": null, \"intrusion_ticks\": 0}}"));
  CHECK_THAT(j, Catch::Contains("\"oscillation\": null"));  // never in a field: nothing measured
}

TEST_CASE("summary.json: the oscillation figure names the joint once the arm was in a field") {
  vf2::hil::ScenarioSummary s;
  s.name = "osc";
  s.oscillation_field_ticks = 500;
  s.oscillation_reversals = 14;
  s.oscillation_joint = 4;
  CHECK_THAT(json_of(s), Catch::Contains("\"oscillation\": {\"worst_reversals_per_window\": 14, \"joint\": \"J5\", \"field_ticks\": 500}"));
  s.oscillation_joint = -1;
  s.oscillation_reversals = 0;
  CHECK_THAT(json_of(s), Catch::Contains("\"oscillation\": {\"worst_reversals_per_window\": 0, \"joint\": null, \"field_ticks\": 500}"));
}
