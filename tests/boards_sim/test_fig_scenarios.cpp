// The multi-run figure scenarios fold their runs into one telemetry.csv (a `run` column first, each
// run's footer kept) and one hash, and stay bit-reproducible. fig-4-15-kf (quick) is the cheapest
// (three SimWorlds, ≈ 8 s simulated).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "vf2/testing/scratch_path.hpp"
#include "vf2/hil/scenario.hpp"

TEST_CASE("fig-4-15-kf (quick): passes, merges its three runs into one CSV and is bit-reproducible", "[sim][figs]") {
  const vf2::hil::ScenarioInfo* info = vf2::hil::find_scenario("fig-4-15-kf");
  REQUIRE(info != nullptr);
  vf2::hil::ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = vf2::testing::scratch_path("vf2_fig_4_15_a");
  const auto a = info->run(opt);
  opt.out_dir = vf2::testing::scratch_path("vf2_fig_4_15_b");
  const auto b = info->run(opt);
  for (const auto& f : a.failures) UNSCOPED_INFO(f);
  REQUIRE(a.passed);
  CHECK(a.telemetry_dropped == 0);
  CHECK(a.telemetry_records == a.ticks);
  CHECK(a.telemetry_hash == b.telemetry_hash);
  CHECK(a.ticks == b.ticks);
  CHECK(a.intrusions == 0);  // the violating run's intrusion is expected and not counted
  CHECK(!std::filesystem::exists(std::filesystem::path(opt.out_dir) / "runs"));  // the parts are gone

  std::ifstream csv(a.telemetry_csv);
  REQUIRE(csv);
  std::string line;
  REQUIRE(std::getline(csv, line));
  CHECK(line.rfind("run,time_ns,tick,", 0) == 0);
  CHECK(line.find(",ee_position_x,ee_position_y,ee_position_z,") != std::string::npos);
  CHECK(line.find(",ee_speed,") != std::string::npos);
  std::set<std::string> runs;
  std::uint64_t rows = 0, footers = 0;
  while (std::getline(csv, line)) {
    if (line.rfind("# run ", 0) == 0) {
      ++footers;
      continue;
    }
    ++rows;
    runs.insert(line.substr(0, line.find(',')));
  }
  CHECK(rows == a.telemetry_records);
  CHECK(runs == std::set<std::string>{"kf_4_36", "kf_low", "kf_4_36_approach"});
  CHECK(footers >= 6);  // each run's summary and hash lines
  CHECK(std::filesystem::exists(std::filesystem::path(a.summary_json).parent_path() / "report.md"));
}

TEST_CASE("fig-3-24-hole (quick): PathFollow in legs reaches every target and is bit-reproducible", "[sim][figs]") {
  const vf2::hil::ScenarioInfo* info = vf2::hil::find_scenario("fig-3-24-hole");
  REQUIRE(info != nullptr);
  vf2::hil::ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = vf2::testing::scratch_path("vf2_fig_3_24_a");
  const auto a = info->run(opt);
  opt.out_dir = vf2::testing::scratch_path("vf2_fig_3_24_b");
  const auto b = info->run(opt);
  for (const auto& f : a.failures) UNSCOPED_INFO(f);
  REQUIRE(a.passed);
  CHECK(a.intrusions == 0);
  CHECK(a.min_clearance_m > 0.0);
  CHECK(a.final_state == "Ready");  // the last leg let go and reset: every leg ran
  CHECK(a.telemetry_records == a.ticks);
  CHECK(a.telemetry_hash == b.telemetry_hash);
  // Four legs at 0.4 m/s with 1 s rests after a 0.55 s bring-up: well under 10 s simulated.
  CHECK(a.simulated_s > 4.5);
  CHECK(a.simulated_s < 10.0);
}
