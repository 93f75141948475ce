// summary.json's clearance per pair and oscillation (issue 16): null where nothing was measured, never 0.0.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vf2/testing/scratch_path.hpp"
#include "vf2/hil/scenario.hpp"

namespace {
std::string json_of(const vf2::hil::ScenarioSummary& s) {
  const std::string path = vf2::testing::scratch_path("vf2_summary_pairs.json");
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

TEST_CASE("summary: without a control task the controller's figures are n/a and null, and the tick size is said") {
  vf2::hil::ScenarioSummary s;  // as table-4-1 leaves it: the robot link alone, 20 us steps over 8 runs
  s.name = "link-only";
  s.ticks = 1'939'081;
  s.tick_s = 20e-6;
  s.runs = 8;
  s.simulated_s = 38.782;
  s.telemetry_records = 3874;
  const std::string text = vf2::hil::format_summary(s);
  CHECK_THAT(text, Catch::Contains("1939081 lockstep steps of 20 us = 38.8 s simulated, summed over its 8 runs"));
  CHECK_THAT(text, Catch::Contains("haptic force          n/a (no control task in this scenario)"));
  CHECK_THAT(text, Catch::Contains("step time             n/a (no control task in this scenario)"));
  CHECK_THAT(text, Catch::Contains("hash n/a (not hashed)"));
  CHECK_THAT(text, !Catch::Contains("0.0 us") && !Catch::Contains("0000000000000000") && !Catch::Contains("0.00 .. 0.00 N"));
  const std::string j = json_of(s);
  CHECK_THAT(j, Catch::Contains("\"haptic_force_max_n\": null") && Catch::Contains("\"step_p99_us\": null") &&
                    Catch::Contains("\"telemetry_hash\": null") && Catch::Contains("\"tick_s\": 0.000020") &&
                    Catch::Contains("\"runs\": 8") && Catch::Contains("\"negative_control\": null"));
  // Negative control of the check: the same summary with a control task that ran prints its figures.
  s.control_task_ran = true;
  s.telemetry_hashed = true;
  s.telemetry_hash = 0x1234;
  s.step_p50_us = 10.0;
  s.step_p99_us = 20.0;
  s.step_max_us = 30.0;
  s.haptic_force_max_n = 9.80665;
  const std::string ran = vf2::hil::format_summary(s);
  CHECK_THAT(ran, Catch::Contains("p99 20.0 us") && Catch::Contains("0.00 .. 9.81 N (0.000 .. 1.000 kgf)") &&
                      Catch::Contains("hash 0000000000001234"));
  CHECK_THAT(json_of(s), Catch::Contains("\"step_p99_us\": 20.00") && Catch::Contains("\"telemetry_hash\": \"0000000000001234\""));
}
