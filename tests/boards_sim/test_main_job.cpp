// The main job (vf2d --board sim --scenario ibeam-blast --quick) passes its criteria and is
// bit-reproducible: the same telemetry hash twice.
#include <catch2/catch.hpp>

#include <filesystem>

#include "vf2/boards/scenario.hpp"

TEST_CASE("Main job: ibeam-blast (quick) passes and is bit-reproducible", "[sim][main-job]") {
  const vf2::boards::ScenarioInfo* info = vf2::boards::find_scenario("ibeam-blast");
  REQUIRE(info != nullptr);
  vf2::boards::ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = (std::filesystem::temp_directory_path() / "vf2_main_job_a").string();
  const auto a = info->run(opt);
  opt.out_dir = (std::filesystem::temp_directory_path() / "vf2_main_job_b").string();
  const auto b = info->run(opt);
  for (const auto& f : a.failures) UNSCOPED_INFO(f);
  REQUIRE(a.passed);
  REQUIRE(a.intrusions == 0);
  REQUIRE(a.estop_reaction_ticks <= 1);
  REQUIRE(a.telemetry_dropped == 0);
  REQUIRE(a.telemetry_records == a.ticks);
  REQUIRE(a.telemetry_hash == b.telemetry_hash);
  REQUIRE(a.ticks == b.ticks);
}
